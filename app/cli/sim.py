"""``pointbot sim``: the paper's hallway navigation experiment, faster than real time.

Each trial runs the whole pipeline on a simulated clock: a virtual operator's synthetic skeleton
frames, the real recognizer, the chosen controller and the robot in the hallway map. The table
(or, with ``--json``, one JSON object ``{"trials": [...], "mean": {...}}``) has the paper's
Table 3 columns per trial and on average.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Any, Literal

import typer
from rich.console import Console
from rich.progress import Progress
from rich.table import Table

from app.cli.options import ConfigOption, PresetOption, SetOption, build_config
from app.cli.tables import COMPACT
from app.robot_sim.experiment import RESULT_KEYS, TrialResult, run_experiment
from app.robot_sim.map import DEFAULT_MAP, load_map


def register(app: typer.Typer) -> None:
    app.command("sim")(sim)


def sim(
    trials: Annotated[int, typer.Option("--trials", min=1, help="Number of trials.")] = 10,
    seed: Annotated[int, typer.Option("--seed", help="Seed of the operator's randomness.")] = 0,
    controller: Annotated[
        Literal["open-loop", "feedback"] | None,
        typer.Option(
            "--controller",
            help="open-loop (the paper: hold the last pointed heading) or feedback (follow "
            "the pointed corridor with wall sensing); default: robot.controller.",
        ),
    ] = None,
    map_file: Annotated[
        Path | None,
        typer.Option(
            "--map", help="Map JSON file (default: the bundled hotel hallway).", dir_okay=False
        ),
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    preset: PresetOption = None,
    config_file: ConfigOption = None,
    overrides: SetOption = None,
) -> None:
    """Runs seeded trials of the hallway experiment and prints the results per trial and mean."""
    config = build_config(config_file, preset, overrides)
    err = Console(stderr=True)
    try:
        hallway = load_map(map_file if map_file is not None else DEFAULT_MAP)
    except ValueError as error:
        raise typer.BadParameter(str(error), param_hint="--map") from None
    name = controller or config.robot.controller
    with Progress(console=err, transient=True, disable=not err.is_terminal) as progress:
        task = progress.add_task(f"{name} trials", total=trials)

        def advance(_: TrialResult) -> None:
            progress.advance(task)

        result = run_experiment(hallway, config, trials, seed, name, on_trial=advance)
    if as_json:
        sys.stdout.write(json.dumps(result) + "\n")
        return
    Console().print(_table(result, name, hallway.name, seed))


def _table(result: dict[str, Any], controller: str, map_name: str, seed: int) -> Table:
    table = Table(
        title=f"pointbot sim: {controller} on {map_name}, seed {seed}",
        title_justify="left",
        **COMPACT,
    )
    table.add_column("trial", justify="right")
    for key in RESULT_KEYS:
        table.add_column(HEADERS.get(key, key), justify="right", no_wrap=True)
    for row in result["trials"]:
        table.add_row(str(row["trial"]), *(_cell(row[key]) for key in RESULT_KEYS))
    mean = result["mean"]
    table.add_section()
    table.add_row("mean", *(_cell(mean[key]) for key in RESULT_KEYS), style="bold")
    return table


#: Column headers: the paper's Table 3 columns, units in the header (the JSON keeps the keys).
HEADERS = {
    "completion_time_s": "time s",
    "gestures": "gestures",
    "wall_hits": "wall hits",
    "success": "success",
    "path_length": "path px",
    "avg_speed": "speed px/s",
}


def _cell(value: Any) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.2f}"
    return str(value)
