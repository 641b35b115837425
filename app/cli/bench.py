"""``pointbot bench``: speed and memory figures, as a table or as one JSON object."""

from __future__ import annotations

import json
import platform
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from app.bench import BENCHMARKS, ON_REQUEST, load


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
    """Runs the benchmarks on this machine, one after another, on one core each."""
    keys = only or [k for k in BENCHMARKS if k not in ON_REQUEST]
    unknown = [k for k in keys if k not in BENCHMARKS]
    if unknown:
        raise typer.BadParameter(
            f"unknown benchmark(s) {unknown}; known: {list(BENCHMARKS)}", param_hint="--only"
        )
    err = Console(stderr=True)
    results: dict[str, object] = {}
    for key in keys:
        with err.status(f"benchmark {key}…"):
            run = load(key)
            results[key] = run(minutes=minutes) if key == "soak" else run()
    results["machine"] = {
        "python": platform.python_version(),
        "processor": platform.processor() or platform.machine(),
        "system": platform.platform(),
    }
    if as_json:
        print(json.dumps(results, indent=2))
        return
    table = Table(title="pointbot bench")
    table.add_column("benchmark")
    table.add_column("figure")
    table.add_column("value", justify="right")
    for key in keys:
        for name, value in _flatten(results[key]):
            table.add_row(key, name, str(value))
    Console().print(table)


def _flatten(value: object, prefix: str = "") -> list[tuple[str, object]]:
    if isinstance(value, dict):
        rows = []
        for k, v in value.items():
            rows += _flatten(v, f"{prefix}.{k}" if prefix else str(k))
        return rows
    return [(prefix, value)]
