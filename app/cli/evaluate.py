"""``pointbot eval``: the paper's accuracy protocol and false positives on recordings."""

from __future__ import annotations

import json
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from app.config import PRESETS
from app.device.frame_format import FrameFormatError
from app.device.recordings import RecordingFormat
from app.evaluation.negatives import evaluate_negatives
from app.evaluation.report import accuracy_table, compare_table, negatives_table, target_lines
from app.evaluation.runs import RAY_METHODS, accuracy_config, compare_configs, prepare, run_accuracy

eval_app = typer.Typer(
    name="eval",
    help="Reproduce the paper's accuracy tables; measure false positives on recordings.",
    no_args_is_help=True,
)


def register(app: typer.Typer) -> None:
    """Adds the ``eval`` command group to the ``pointbot`` app."""
    app.add_typer(eval_app, name="eval")


class _LazyProgress:
    """A rich progress bar on stderr that only appears once a run has taken a second.

    Short runs (tests, small trial counts) print nothing extra; stdout stays clean for --json.
    """

    def __init__(self, console: Console, total: int, description: str) -> None:
        self._progress = Progress(
            TextColumn("{task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            TimeElapsedColumn(),
            console=console,
            transient=True,
        )
        self._task = self._progress.add_task(description, total=total)
        self._since = time.monotonic()
        self._shown = False

    def advance(self, steps: int = 1) -> None:
        self._progress.advance(self._task, steps)
        if not self._shown and time.monotonic() - self._since > 1.0:
            self._progress.start()
            self._shown = True

    def describe(self, description: str) -> None:
        self._progress.update(self._task, description=description)

    def stop(self) -> None:
        if self._shown:
            self._progress.stop()


@contextmanager
def _progress(console: Console, total: int, description: str) -> Iterator[_LazyProgress]:
    bar = _LazyProgress(console, total, description)
    try:
        yield bar
    finally:
        bar.stop()


def _stdout_console() -> Console:
    """Tables need ~110 columns; a pipe or file would otherwise get rich's 80."""
    out = Console()
    return out if out.is_terminal else Console(width=120)


def _check_choice(value: str | None, choices: tuple[str, ...] | list[str], hint: str) -> None:
    if value is not None and value not in choices:
        raise typer.BadParameter(
            f"unknown value {value!r}; expected one of {', '.join(choices)}", param_hint=hint
        )


@eval_app.command("accuracy")
def accuracy(
    trials: Annotated[
        int, typer.Option("--trials", min=1, max=10000, help="Trials per direction.")
    ] = 10,
    seed: Annotated[int, typer.Option("--seed", help="Seed of the trial set (people, noise).")] = 0,
    preset: Annotated[
        str, typer.Option("--preset", help=f"Detection preset: {' | '.join(PRESETS)}.")
    ] = "robust",
    method: Annotated[
        str | None,
        typer.Option(
            "--method", help=f"Ray method: {' | '.join(RAY_METHODS)} (default: preset's)."
        ),
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    plots: Annotated[
        Path | None,
        typer.Option(
            "--plots",
            help="Write box plots (PNG) of error and detection time here.",
            file_okay=False,
        ),
    ] = None,
    compare: Annotated[
        bool,
        typer.Option(
            "--compare",
            help="Run every ray method under both presets on the same trials and print one table.",
        ),
    ] = False,
) -> None:
    """The paper's protocol: 1 m from the sensor, 7 directions, TRIALS synthetic people each."""
    _check_choice(preset, list(PRESETS), "--preset")
    _check_choice(method, RAY_METHODS, "--method")
    err = Console(stderr=True)
    configs = compare_configs() if compare else [accuracy_config(preset, method)]
    count = trials * 7
    with _progress(err, count * (1 + len(configs)), "rendering trials") as bar:
        rendered = prepare(trials, seed, progress=bar.advance)
        runs: list[dict[str, Any]] = []
        results_of_first = None
        for config in configs:
            bar.describe(f"{config.preset} / {config.detection.ray_method}")
            summary, results = run_accuracy(rendered, config, progress=bar.advance)
            summary["config"]["trials_per_direction"] = trials
            summary["config"]["seed"] = seed
            runs.append(summary)
            results_of_first = results if results_of_first is None else results_of_first
    assert results_of_first is not None
    if plots is not None:
        from app.evaluation.plots import PlotsUnavailable, write_plots

        first = runs[0]["config"]
        try:
            paths = write_plots(
                results_of_first,
                plots,
                f"({first['preset']}, {first['method']})",
                hold_s=configs[0].detection.hold_s,
            )
        except PlotsUnavailable as error:
            err.print(f"[red]error:[/red] {escape(str(error))}", highlight=False, soft_wrap=True)
            raise typer.Exit(code=2) from None
        for path in paths:
            err.print(f"wrote {escape(str(path))}", highlight=False)
    if as_json:
        print(json.dumps({"runs": runs} if compare else runs[0], indent=2))
        return
    out = _stdout_console()
    if compare:
        out.print(compare_table(runs))
        return
    out.print(accuracy_table(runs[0]))
    for line in target_lines(runs[0]):
        out.print(line)


@eval_app.command("negatives")
def negatives(
    files: Annotated[
        list[Path],
        typer.Argument(
            help="Recordings of non-pointing activity: .jsonl or NTU .skeleton.",
            exists=True,
            dir_okay=False,
        ),
    ],
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    fmt: Annotated[
        RecordingFormat, typer.Option("--format", help="File format; auto goes by extension.")
    ] = "auto",
) -> None:
    """Pointing events per minute for each preset: every one of them is a false positive."""
    err = Console(stderr=True)
    with _progress(err, len(files), "replaying recordings") as bar:
        try:
            result = evaluate_negatives(
                files,
                fmt=fmt,
                on_warning=lambda m: err.print(f"warning: {m}", highlight=False),
                progress=bar.advance,
            )
        except (FrameFormatError, OSError, ValueError) as error:
            err.print(f"[red]error:[/red] {escape(str(error))}", highlight=False, soft_wrap=True)
            raise typer.Exit(code=2) from None
    if as_json:
        print(json.dumps(result, indent=2))
        return
    _stdout_console().print(negatives_table(result))
