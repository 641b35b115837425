"""The ingest-latency benchmark on a few gestures against a real server on loopback."""

from __future__ import annotations

import itertools

import pytest

from app.config import PointbotConfig

pytest.importorskip("app.server")

from app.bench import ingest


def test_detection_frames_are_one_per_gesture() -> None:
    frames = ingest.gesture_stream(3, seed=1)
    triggers = sorted(ingest.detection_frames(frames, PointbotConfig()))
    assert len(triggers) == 3
    # Each fires about a hold time after its raise began; the gestures are ~3 s apart.
    gaps = [frames[b].t - frames[a].t for a, b in itertools.pairwise(triggers)]
    assert all(2.5 < g < 4.0 for g in gaps)


def test_every_expected_event_arrives_and_latencies_are_reported() -> None:
    result = ingest.bench_ingest_latency(gestures=3, rate_hz=600.0)
    assert set(result) >= {"p50_ms", "p99_ms", "matched", "expected_events"}
    assert result["expected_events"] == result["matched"] == 3
    assert result["unexpected_events"] == 0
    assert 0.0 < result["p50_ms"] <= result["p99_ms"] <= result["max_ms"]
    assert result["input_errors"]["total"] == 0
