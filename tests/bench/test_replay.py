"""The replay benchmark on a short recording: the file it writes and the JSON it returns."""

from __future__ import annotations

from pathlib import Path

import pytest

import app.bench.replay as replay
from app.device.frame_format import read_frames


def test_recording_is_tiled_into_one_strictly_increasing_stream(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(replay, "TILE_S", 1.0)
    path = tmp_path / "r.jsonl"
    count = replay.write_recording(path, seconds=3.0)
    frames = list(read_frames(path))  # raises if t ever fails to increase
    assert len(frames) == count
    # 30 Hz with the sensor model's rare dropped frames.
    assert 85 <= count <= 90
    assert frames[-1].t < 3.0
    assert all(len(f.bodies) == 1 for f in frames)


def test_bench_replay_reports_throughput_of_the_whole_file() -> None:
    result = replay.bench_replay(seconds=2.0)
    assert set(result) >= {"frames_per_s", "frames", "recording_s", "parse_frames_per_s"}
    assert 55 <= result["frames"] <= 60
    assert result["recording_s"] == 2.0
    assert result["frames_per_s"] > 0
    assert result["frames_per_s"] == pytest.approx(result["frames"] / result["seconds"], rel=0.01)
