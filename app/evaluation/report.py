"""Rich tables of the evaluation results, with the paper's figures beside pointbot's."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from rich.table import Table

from app.evaluation.summary import (
    PAPER_MEAN_DETECTION_S,
    PAPER_MEAN_ERROR_DEG,
    PAPER_MEDIAN_ERROR_DEG,
    PAPER_OVERALL_MEAN_DEG,
    PAPER_OVERALL_SD_DEG,
)


def _f(value: float | None, digits: int = 2) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def _frames(seconds: float | None, fps: float = 30.0) -> str:
    return "–" if seconds is None else f"{seconds * fps:.2f}"


def accuracy_table(summary: dict[str, Any]) -> Table:
    """Per direction: pointbot's error and detection figures, then the paper's (Table 1)."""
    config = summary.get("config", {})
    medians = ", ".join(f"{d} {v:.2f}°" for d, v in PAPER_MEDIAN_ERROR_DEG.items())
    table = Table(
        title=f"pointbot eval accuracy: preset {config.get('preset')}, ray {config.get('method')}",
        caption="mean°/median°/sd°: error against the intended target (aim model included); "
        "recog°: against where the arm really pointed (the recognizer's own error); detect s: "
        "from the arm entering the band of the preset's criterion; lat. fr: frames beyond an "
        "ideal recognizer by that criterion. The paper reports medians only for "
        f"{medians}; its overall sd is {PAPER_OVERALL_SD_DEG:.2f}°; ¹ its Table 2 detection "
        "time (a different definition: time to detect and compute).",
        title_justify="left",
    )
    for name in ("dir", "found", "mean°", "median°", "sd°", "recog°", "detect s", "lat. fr",
                 "paper mean°", "paper detect s"):  # fmt: skip
        table.add_column(name, justify="left" if name == "dir" else "right")
    for direction, fig in summary["directions"].items():
        table.add_row(direction, *_figure_cells(fig), _f(PAPER_MEAN_ERROR_DEG.get(direction)), "")
    table.add_section()
    table.add_row(
        "all",
        *_figure_cells(summary["overall"]),
        f"{PAPER_OVERALL_MEAN_DEG:.2f}",
        f"{PAPER_MEAN_DETECTION_S:.2f}¹",
    )
    return table


def scenarios_table(scenarios: Sequence[dict[str, Any]]) -> Table:
    """The same protocol on other conditions: a tilted sensor, pointing at the floor."""
    table = Table(
        title="the same protocol, other conditions (overall figures)", title_justify="left"
    )
    for name in ("condition", "preset", "found", "mean°", "median°", "recog°", "detect s",
                 "lat. fr"):  # fmt: skip
        table.add_column(name, justify="left" if name in ("condition", "preset") else "right")
    for scenario in scenarios:
        overall = scenario["overall"]
        table.add_row(
            scenario["name"],
            scenario["preset"],
            f"{overall['detected']}/{overall['trials']}",
            _f(overall["mean_error_deg"]),
            _f(overall["median_error_deg"]),
            _f(overall["mean_recognizer_error_deg"]),
            _f(overall["mean_detection_s"], 3),
            _frames(overall["mean_latency_s"]),
        )
    return table


def _figure_cells(fig: dict[str, Any]) -> list[str]:
    """pointbot's cells of one row (a direction's figures or the overall ones)."""
    return [
        f"{fig['detected']}/{fig['trials']}",
        _f(fig["mean_error_deg"]),
        _f(fig["median_error_deg"]),
        _f(fig["std_error_deg"]),
        _f(fig["mean_recognizer_error_deg"]),
        _f(fig["mean_detection_s"], 3),
        _frames(fig["mean_latency_s"]),
    ]


def target_lines(summary: dict[str, Any]) -> list[str]:
    """The issue's two targets, met or not, in words."""
    targets = summary["targets"]
    overall = summary["overall"]
    ok = {True: "[green]met[/green]", False: "[red]missed[/red]"}
    recog = overall["mean_recognizer_error_deg"]
    return [
        f"mean error {_f(overall['mean_error_deg'])}° < paper {targets['paper_mean_error_deg']}°:"
        f" {ok[targets['mean_error_below_paper']]}",
        f"mean error < {targets['goal_error_deg']:.0f}°: against the intended target "
        f"{_f(overall['mean_error_deg'])}° {ok[targets['error_below_goal']]}, against the arm's "
        f"true direction {_f(recog)}° {ok[targets['recognizer_error_below_goal']]}",
        f"mean recognizer latency beyond the hold {_f(overall['mean_latency_s'], 4)} s ≤ one "
        f"frame ({targets['latency_limit_s']:.4f} s): {ok[targets['latency_within_limit']]} "
        f"(detection time from band entry {_f(overall['mean_detection_s'], 3)} s)",
    ]


def compare_table(runs: Sequence[dict[str, Any]]) -> Table:
    """One row per (preset, ray method) on the same trials."""
    table = Table(
        title="pointbot eval accuracy --compare (same trials for every row)", title_justify="left"
    )
    for name in ("preset", "ray", "found", "mean°", "median°", "sd°", "recog°", "detect s",
                 "lat. fr", "max detect s"):  # fmt: skip
        table.add_column(name, justify="left" if name in ("preset", "ray") else "right")
    for run in runs:
        overall = run["overall"]
        table.add_row(
            run["config"]["preset"],
            run["config"]["method"],
            f"{overall['detected']}/{overall['trials']}",
            _f(overall["mean_error_deg"]),
            _f(overall["median_error_deg"]),
            _f(overall["std_error_deg"]),
            _f(overall["mean_recognizer_error_deg"]),
            _f(overall["mean_detection_s"], 3),
            _frames(overall["mean_latency_s"]),
            _f(overall["max_detection_s"], 3),
        )
    return table


def negatives_table(result: dict[str, Any]) -> Table:
    """Pointing events per minute of non-pointing activity, per file and preset."""
    presets = list(result["presets"])
    table = Table(
        title="pointbot eval negatives: pointing_started per minute (lower is better)",
        title_justify="left",
    )
    table.add_column("file")
    table.add_column("seconds", justify="right")
    for preset in presets:
        table.add_column(f"{preset} events", justify="right")
        table.add_column(f"{preset} /min", justify="right")
    for name, entry in result["files"].items():
        cells = [name, _f(entry["seconds"], 1)]
        for preset in presets:
            cells += [str(entry[preset]["events"]), _f(entry[preset]["per_minute"])]
        table.add_row(*cells)
    table.add_section()
    cells = ["total", _f(result["seconds"], 1)]
    for preset in presets:
        cells += [
            str(result["presets"][preset]["events"]),
            _f(result["presets"][preset]["per_minute"]),
        ]
    table.add_row(*cells)
    return table
