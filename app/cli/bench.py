"""``pointbot bench``: speed and memory figures, as a table against their targets or as JSON."""

from __future__ import annotations

import json
import os
import platform
import time
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from app.bench import BENCHMARKS, ON_REQUEST, load
from app.bench.goals import FIGURE_GOALS, check_goals


def register(app: typer.Typer) -> None:
    app.command("bench")(bench)


def bench(
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    only: Annotated[
        list[str] | None,
        typer.Option("--only", help=f"Run only these benchmarks: {', '.join(BENCHMARKS)}."),
    ] = None,
    minutes: Annotated[
        float, typer.Option("--minutes", min=0.1, help="How long the soak benchmark runs.")
    ] = 1.0,
) -> None:
    """Runs the benchmarks one after another and prints each figure against its target.

    Progress goes to stderr; the table (or, with --json, one JSON object) to stdout. Targets
    that compare two figures use figures of this one run: the machine's load moves both. The
    soak benchmark runs only when asked for (--only soak).
    """
    keys = only or [k for k in BENCHMARKS if k not in ON_REQUEST]
    unknown = [k for k in keys if k not in BENCHMARKS]
    if unknown:
        raise typer.BadParameter(
            f"unknown benchmark(s) {unknown}; known: {list(BENCHMARKS)}", param_hint="--only"
        )
    results = run_benchmarks(keys, Console(stderr=True), minutes)
    results["goals"] = check_goals(results)
    results["machine"] = _machine()
    if as_json:
        print(json.dumps(results, indent=2))
        return
    Console().print(results_table(keys, results))


def run_benchmarks(keys: list[str], err: Console, minutes: float = 1.0) -> dict[str, Any]:
    """Runs ``keys`` in order with a progress bar on ``err``; one line per finished benchmark.

    The bar is redrawn between benchmarks only, never while one runs: a bar that refreshes
    itself does so from a thread of its own, which takes the interpreter from the code being
    timed (measured: the six-body recognizer passes 4–9 % slower, the one-body ones not
    measurably).
    """
    results: dict[str, Any] = {}
    columns = (
        TextColumn("[bold]bench[/bold] {task.description}"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total}"),
        TimeElapsedColumn(),
    )
    with Progress(*columns, console=err, transient=True, auto_refresh=False) as progress:
        task = progress.add_task(keys[0] if keys else "", total=len(keys))
        for key in keys:
            # The bar stands still while a benchmark runs: the soak, which takes minutes, says how
            # many.
            description = f"{key} (runs {minutes:g} min)" if key == "soak" else key
            progress.update(task, description=description, refresh=True)
            started = time.perf_counter()
            run = load(key)
            results[key] = run(minutes=minutes) if key == "soak" else run()
            progress.console.print(f"bench {key}: done in {time.perf_counter() - started:.1f} s")
            progress.advance(task)
            progress.refresh()
    return results


def results_table(keys: list[str], results: dict[str, Any]) -> Table:
    """Every figure with its target and whether it is met, then the goals between figures."""
    table = Table(title="pointbot bench", title_justify="left")
    for column, justify in (("figure", "left"), ("value", "right"), ("target", "left")):
        table.add_column(column, justify=justify)  # type: ignore[arg-type]
    table.add_column("met", justify="center")
    goals: dict[str, Any] = results.get("goals", {})
    for key in keys:
        for name, value in _flatten(results[key], key):
            outcome = goals.get(name) if name in FIGURE_GOALS else None
            table.add_row(name, _format(value), *_target_cells(outcome))
        table.add_section()
    for name, outcome in goals.items():
        if name not in FIGURE_GOALS:
            table.add_row(name, _format(outcome["value"]), *_target_cells(outcome))
    return table


def _target_cells(outcome: dict[str, Any] | None) -> tuple[str, str]:
    if outcome is None:
        return "", ""
    met = outcome["met"]
    verdict = "[green]met[/green]" if met else ("[red]not met[/red]" if met is False else "?")
    return outcome["target"], verdict


def _format(value: object) -> str:
    if isinstance(value, float):
        return f"{value:,.4g}" if abs(value) < 1000 else f"{value:,.0f}"
    if isinstance(value, int) and not isinstance(value, bool):
        return f"{value:,}"
    if isinstance(value, list):
        return ", ".join(_format(v) for v in value)
    return str(value)


def _flatten(value: object, prefix: str = "") -> list[tuple[str, object]]:
    if isinstance(value, dict):
        rows = []
        for k, v in value.items():
            rows += _flatten(v, f"{prefix}.{k}" if prefix else str(k))
        return rows
    return [(prefix, value)]


def _machine() -> dict[str, Any]:
    """What the figures were measured on; the benchmarks are not pinned to a core."""
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        usable = os.cpu_count()
    return {
        "python": platform.python_version(),
        "processor": platform.processor() or platform.machine(),
        "system": platform.platform(),
        "cpus": os.cpu_count(),
        "cpus_usable": usable,
        "load_avg_1min": round(os.getloadavg()[0], 2),
    }
