"""``pointbot detect`` end to end, as a user runs it: a subprocess on real files."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from app.device.frame_format import encode_frame, encode_header
from app.pipeline.skeleton import Frame
from tests.poses import HEAD_Y, skeleton


def pointbot(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "app", *args], capture_output=True, text=True, timeout=120
    )


def write_pointing_recording(path: Path, heading: float) -> None:
    frames = [
        Frame(
            k / 30,
            (skeleton("p", right=(heading, 90.0) if k >= 10 else (None, 0.0), left_hand_y=HEAD_Y),),
        )
        for k in range(60)
    ]
    path.write_text("\n".join([encode_header(), *map(encode_frame, frames)]) + "\n")


def test_detect_writes_events_per_source(tmp_path: Path) -> None:
    north, east = tmp_path / "north.jsonl", tmp_path / "east.jsonl"
    write_pointing_recording(north, 0.0)
    write_pointing_recording(east, 90.0)
    result = pointbot("detect", str(north), str(east), "--preset", "paper")
    assert result.returncode == 0, result.stderr
    events = [json.loads(line) for line in result.stdout.splitlines()]
    started = [e for e in events if e["type"] == "pointing_started"]
    assert [(e["source"], e["compass"]) for e in started] == [
        ("north.jsonl", "N"),
        ("east.jsonl", "E"),
    ]
    # Each file gets a fresh recognizer: both detect at the same moment of their own stream.
    assert [e["t"] for e in started] == [pytest.approx(40 / 30)] * 2
    assert all(e["detection_s"] == pytest.approx(1.0) for e in started)
    assert "north.jsonl" in result.stderr and "pointing" in result.stderr


def test_detect_config_file_and_set_override(tmp_path: Path) -> None:
    recording = tmp_path / "r.jsonl"
    write_pointing_recording(recording, 45.0)
    config = tmp_path / "config.json"
    config.write_text(json.dumps({"preset": "paper", "detection": {"hold_s": 0.5}}))
    result = pointbot("detect", str(recording), "--config", str(config))
    started = [json.loads(x) for x in result.stdout.splitlines() if "pointing_started" in x]
    assert started[0]["t"] == pytest.approx(25 / 30)
    result = pointbot(
        "detect", str(recording), "--config", str(config), "--set", "detection.hold_s=0.2"
    )
    started = [json.loads(x) for x in result.stdout.splitlines() if "pointing_started" in x]
    assert started[0]["t"] == pytest.approx(16 / 30)


def test_detect_bad_input_exits_non_zero_with_location(tmp_path: Path) -> None:
    bad = tmp_path / "bad.jsonl"
    bad.write_text(
        '{"t": 0, "bodies": []}\n{"t": 1, "bodies": [{"id": "1", "joints": '
        '{"Head": [0, NaN, 2]}}]}\n'
    )
    result = pointbot("detect", str(bad))
    assert result.returncode == 2
    assert "bad.jsonl: line 2: bodies[0]: joint 'Head' has a non-finite coordinate" in result.stderr
    result = pointbot("detect", str(tmp_path / "missing.jsonl"))
    assert result.returncode == 2
    result = pointbot("detect", str(bad), "--set", "detection.tolerance_m=-1")
    assert result.returncode == 2
    assert "tolerance_m" in result.stderr


def test_detect_on_real_ntu_samples(ntu_files: list[Path]) -> None:
    robust = pointbot("detect", *map(str, ntu_files))
    assert robust.returncode == 0, robust.stderr
    assert [json.loads(x)["type"] for x in robust.stdout.splitlines()] == []
    paper = pointbot("detect", "--preset", "paper", *map(str, ntu_files))
    started = [json.loads(x) for x in paper.stdout.splitlines() if "pointing_started" in x]
    # The paper's criterion alone is fooled by reading (A011) and rubbing hands (A034).
    assert sorted(e["source"][16:20] for e in started) == ["A011", "A034"]
