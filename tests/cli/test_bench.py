"""``pointbot bench``'s own behaviour: what it does around the benchmarks it times."""

from __future__ import annotations

import io
import threading
import time
from typing import Any

import pytest
from rich.console import Console

from app import bench as bench_registry
from app.cli.bench import run_benchmarks

_seen_during_run: list[set[str]] = []


def probe_benchmark() -> dict[str, Any]:
    """A benchmark that notes which threads run beside it, for longer than a display refresh."""
    time.sleep(0.3)  # rich redraws a self-refreshing bar every 0.1 s
    _seen_during_run.append({thread.name for thread in threading.enumerate()})
    return {"threads": len(_seen_during_run[-1])}


def test_no_thread_of_the_bench_runs_beside_a_timed_benchmark(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # A thread that redraws the progress bar would take the interpreter from the code being
    # timed, in the middle of its passes.
    monkeypatch.setitem(bench_registry.BENCHMARKS, "probe", f"{__name__}:probe_benchmark")
    _seen_during_run.clear()
    before = {thread.name for thread in threading.enumerate()}
    err = io.StringIO()
    results = run_benchmarks(["probe", "probe"], Console(file=err, force_terminal=True))
    # Each benchmark ran once, and its own figures are what the run reports under its key.
    assert len(_seen_during_run) == 2
    assert results == {"probe": {"threads": len(_seen_during_run[-1])}}
    # Threads other tests left may end meanwhile; none may have been started by the bench.
    assert all(seen <= before for seen in _seen_during_run), (_seen_during_run, before)
    # The bar still shows progress, between benchmarks.
    shown = err.getvalue()
    assert "bench probe: done in" in shown
    assert "1/2" in shown and "2/2" in shown
