"""The recognizer benchmark on a short stream: passes, throughput and latency figures."""

from __future__ import annotations

from app.bench.recognizer import bench_recognizer


def test_bench_recognizer_reports_the_fastest_and_the_median_pass() -> None:
    result = bench_recognizer(seconds=4.0, passes=3)
    for key in ("bodies_1", "bodies_6"):
        r = result[key]
        assert r["passes"] == 3 and r["gc"] == "on"
        assert r["frames"] >= 110  # at least 4 s at 30 Hz (the last gesture is finished)
        assert r["frames_per_s"] >= r["frames_per_s_median"] > 0
        assert 0 < r["p50_us"] <= r["p99_us"]
