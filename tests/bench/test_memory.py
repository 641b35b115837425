"""The memory benchmark on seconds instead of minutes: checkpoints, the child process, the JSON."""

from __future__ import annotations

import pytest

from app.bench import memory


def test_run_samples_rss_at_every_checkpoint() -> None:
    result = memory.run(seconds=2.0, checkpoint_s=0.5)
    assert result["frames"] == 60
    assert len(result["rss_by_checkpoint_mb"]) == 4
    assert result["pipeline"] in {"runtime", "direct"}
    assert 10.0 < result["rss_mb"] <= result["peak_mb"] + 1e-6


def test_rss_reads_proc_status() -> None:
    # Allocating 50 MB and touching it must show up in the resident set.
    before = memory.rss_mb()
    block = bytearray(50 * 1024 * 1024)
    for i in range(0, len(block), 4096):
        block[i] = 1
    assert memory.rss_mb() - before == pytest.approx(50.0, abs=8.0)
    del block


def test_bench_memory_runs_each_length_in_a_fresh_interpreter() -> None:
    result = memory.bench_memory(short_s=1.0, long_s=2.0)
    assert set(result) >= {"rss_1min_mb", "rss_10min_mb", "growth_mb", "pipeline"}
    assert result["growth_mb"] == pytest.approx(
        result["rss_10min_mb"] - result["rss_1min_mb"], abs=0.02
    )
    assert len(result["rss_by_minute_10min_run_mb"]) == 0  # 2 s: no whole minute yet
    assert (result["short_s"], result["long_s"]) == (1.0, 2.0)
