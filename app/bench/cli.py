"""Start-up of the command line: ``pointbot --help`` against importing typer and rich alone.

Every ``pointbot`` command starts a fresh interpreter, so its start-up is paid on every use.
The floor is the interpreter plus the two libraries the CLI is built on; ``help_over_import``
is the wall time of ``python -m app --help`` over that of ``python -c "import typer, rich"``,
each the fastest of several runs (medians reported too), alternated so that a burst of load
hits both alike.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

_ROOT = Path(__file__).resolve().parents[2]


def _wall_s(args: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, *args],
        cwd=_ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        check=True,
    )
    return time.perf_counter() - start


def bench_cli(runs: int = 9) -> dict[str, Any]:
    """``{"help_s", "import_typer_rich_s", "help_over_import", "runs"}``: the fastest run of each
    (the one another job disturbed least, as the recognizer's fastest pass), and the medians."""
    help_s: list[float] = []
    import_s: list[float] = []
    _wall_s(["-m", "app", "--help"])  # warm the file cache and the bytecode
    for _ in range(runs):
        import_s.append(_wall_s(["-c", "import typer, rich"]))
        help_s.append(_wall_s(["-m", "app", "--help"]))
    help_median, import_median = statistics.median(help_s), statistics.median(import_s)
    return {
        "help_s": round(min(help_s), 4),
        "import_typer_rich_s": round(min(import_s), 4),
        "help_over_import": round(min(help_s) / min(import_s), 3),
        "help_median_s": round(help_median, 4),
        "import_typer_rich_median_s": round(import_median, 4),
        "help_over_import_median": round(help_median / import_median, 3),
        "runs": runs,
    }
