"""Every numbered example runs as a user would run it, and says what it should.

Examples run in a subprocess with this checkout first on the path; the ones that talk to a
server get a real one on a free loopback port (started by the test or by the example itself).
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from app.config import PointbotConfig
from app.device import FrameRecorder, iter_frames, open_source_spec
from app.server import start_server

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"
TIMEOUT_S = 120


def run_example(name: str, *args: str, cwd: Path) -> str:
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / name), *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=TIMEOUT_S,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def python_blocks(markdown: Path) -> list[str]:
    return re.findall(r"```python\n(.*?)```", markdown.read_text(encoding="utf-8"), re.S)


def test_every_example_is_numbered_and_tested() -> None:
    names = sorted(p.name for p in EXAMPLES.glob("*.py"))
    assert names == [
        "00_recognize_recording.py",
        "01_subscribe_events.py",
        "02_post_frames.py",
        "03_hallway_sim.py",
        "04_virtual_operator.py",
        "05_kinect2_bridge.py",
    ]


def test_00_recognizes_a_recorded_scene(tmp_path: Path) -> None:
    out = run_example("00_recognize_recording.py", cwd=tmp_path)
    assert out.strip().endswith("7 gestures in scene.jsonl")
    compasses = re.findall(r"points\s+(\w+) ", out)
    assert compasses == ["N", "NE", "NW", "E", "W", "SE", "SW"]


def test_00_reads_a_given_recording_and_prints_the_wire_json(tmp_path: Path) -> None:
    path = tmp_path / "walk.jsonl"
    with FrameRecorder(path) as recorder:
        for frame in iter_frames(open_source_spec("scenario:pointing", realtime=False)):
            recorder.write(frame)
    out = run_example("00_recognize_recording.py", str(path), "--json", cwd=tmp_path)
    events = [json.loads(line) for line in out.splitlines()[:-1]]
    started = [e for e in events if e["type"] == "pointing_started"]
    assert len(started) == 7 and started[0]["compass"] == "N"
    assert set(started[0]) == {
        "type", "t", "body_id", "arm", "direction", "heading_deg", "compass", "speed",
        "detection_s",
    }  # fmt: skip


def test_01_prints_the_events_of_a_running_server(tmp_path: Path) -> None:
    with start_server(PointbotConfig(), "synthetic", viser_port=None) as server:
        out = run_example(
            "01_subscribe_events.py", "--url", f"{server.ws_url}/ws/events", "--count", "1",
            cwd=tmp_path,
        )  # fmt: skip
        assert server.runtime.bus.counts["pointing_started"] >= 1
    assert "pointing_started" in out and out.strip().endswith("1 gestures seen")


def test_02_posts_frames_to_its_own_ingest_server(tmp_path: Path) -> None:
    out = run_example("02_post_frames.py", "--heading", "90", cwd=tmp_path)
    posted, processed = map(int, re.search(r"posted (\d+) frames; .* (\d+)$", out, re.M).groups())
    assert posted == processed > 100
    heading = float(re.search(r"heading ([\d.]+)°", out).group(1))
    assert heading == pytest.approx(90.0, abs=5.0)


def test_03_steers_the_robot_to_the_goal(tmp_path: Path) -> None:
    out = run_example("03_hallway_sim.py", "--controller", "feedback", cwd=tmp_path)
    assert "feedback: reached the goal in" in out
    assert int(re.search(r"(\d+) wall hits", out).group(1)) <= 2


def test_04_reports_heading_errors_of_a_few_degrees(tmp_path: Path) -> None:
    out = run_example("04_virtual_operator.py", cwd=tmp_path)
    errors = [float(e) for e in re.findall(r"error ([+-][\d.]+)°", out)]
    assert len(errors) == 4 and max(abs(e) for e in errors) < 10.0


def test_05_explains_itself_without_the_windows_sdk(tmp_path: Path) -> None:
    out = run_example("05_kinect2_bridge.py", "--help", cwd=tmp_path)
    assert "--url" in out and "Kinect v2" in out


def test_the_readme_python_example_runs_as_written(tmp_path: Path) -> None:
    blocks = python_blocks(REPO / "README.md")
    assert blocks, "README.md has a Python example"
    script = tmp_path / "readme_example.py"
    script.write_text(blocks[0], encoding="utf-8")
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    done = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True,
        timeout=TIMEOUT_S,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert len(re.findall(r"points (N|NE|NW|E|W|SE|SW) ", done.stdout)) == 7


def test_the_api_guide_recognizes_a_recording(tmp_path: Path) -> None:
    with FrameRecorder(tmp_path / "walk.jsonl") as recorder:
        for frame in iter_frames(open_source_spec("scenario:pointing", realtime=False)):
            recorder.write(frame)
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    for block in python_blocks(REPO / "docs" / "api.md"):
        script = tmp_path / "guide.py"
        script.write_text(block, encoding="utf-8")
        done = subprocess.run(
            [sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True,
            text=True, timeout=TIMEOUT_S,
        )  # fmt: skip
        assert done.returncode == 0, f"{block}\n{done.stderr}"
