"""The webcam source on a real video made from a real photo; errors without camera or package."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from app.device.camera.pose import CameraSetupError, require_mediapipe
from app.device.recordings import read_recording
from app.device.registry import open_source, parse_source_spec
from app.device.source import EndOfStream, iter_frames
from app.pipeline.skeleton import NOT_TRACKED, TRACKED, Joint
from tests.camera_support import cameraman_video, require_camera_extra

REPO = Path(__file__).resolve().parents[3]


def test_the_source_grammar_names_cameras_and_video_files():
    assert parse_source_spec("webcam") == ("webcam", {})  # camera 0
    assert parse_source_spec("webcam:1") == ("webcam", {"device": "1"})
    assert parse_source_spec("webcam:clips/point.mp4") == ("webcam", {"device": "clips/point.mp4"})
    assert parse_source_spec("realsense") == ("realsense", {})
    assert parse_source_spec("realsense:845112070123") == ("realsense", {"serial": "845112070123"})


def test_without_mediapipe_the_error_says_what_to_install(monkeypatch):
    for name in [m for m in sys.modules if m == "mediapipe" or m.startswith("mediapipe.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "mediapipe", None)  # import mediapipe now fails
    with pytest.raises(CameraSetupError, match=r"pip install 'pointbot\[camera\]'"):
        require_mediapipe()
    with pytest.raises(CameraSetupError, match="MediaPipe is not installed"):
        open_source("webcam", device=0)


@pytest.fixture(scope="module")
def video(tmp_path_factory: pytest.TempPathFactory) -> Path:
    require_camera_extra()
    return cameraman_video(tmp_path_factory.mktemp("camera") / "cameraman.avi", frames=12)


def test_only_the_bundled_full_model_is_used_and_nothing_is_downloaded(video, monkeypatch):
    from app.device.camera.pose import PoseEstimator, bundled_models

    def no_network(*args, **kwargs):
        raise AssertionError(f"a download was attempted: {args}")

    monkeypatch.setattr(urllib.request, "urlopen", no_network)
    assert bundled_models() == ("full",)
    PoseEstimator("full").close()  # builds the graph offline
    with pytest.raises(CameraSetupError, match=r"pose_landmark_lite\.tflite missing"):
        PoseEstimator("lite")
    with pytest.raises(CameraSetupError, match="does not download models"):
        PoseEstimator("heavy")


def test_a_video_file_becomes_one_tracked_person_per_frame_on_the_video_clock(video):
    source = open_source("webcam", device=str(video), realtime=False)
    frames = list(iter_frames(source, timeout=5.0))
    with pytest.raises(EndOfStream):  # and again: a finished file stays finished
        source.read(0.1)
    status = source.status()
    source.stop()
    assert source.read(0.1) is None  # stopped
    assert len(frames) == 12
    np.testing.assert_allclose([f.t for f in frames], np.arange(12) / 30.0, atol=1e-9)
    assert all(len(f.bodies) == 1 and f.bodies[0].id == "1" for f in frames)
    first = frames[0].bodies[0]
    for frame in frames:
        body = frame.bodies[0]
        for joint in (Joint.Head, Joint.ShoulderLeft, Joint.ShoulderRight, Joint.ElbowRight,
                      Joint.WristRight, Joint.HandRight, Joint.SpineBase):  # fmt: skip
            assert body.tracking[joint] == TRACKED, joint.name
        assert body.tracking[Joint.AnkleLeft] == NOT_TRACKED
        # The photo sways by 3 px at most: the skeleton stays where it was, in Kinect axes.
        np.testing.assert_allclose(
            body.joints[Joint.ShoulderLeft], first.joints[Joint.ShoulderLeft], atol=0.08
        )
        assert body.joints[Joint.Head, 1] > body.joints[Joint.SpineBase, 1] + 0.3
        assert body.joints[Joint.ShoulderLeft, 0] < body.joints[Joint.ShoulderRight, 0]
        assert 0.5 < body.joints[Joint.SpineBase, 2] < 3.5
    assert status.finished and status.frames == 12 and status.frames_dropped == 0
    assert status.errors == 0 and status.last_error is None
    camera = status.detail["camera"]
    assert camera["resolution"] == [512, 512] and camera["fps"] == 30.0
    assert camera["frames_without_person"] == 0
    assert camera["capture_to_frame_ms"]["p50"] > 0
    assert status.detail["model"] == "mediapipe pose full"


def test_a_looping_video_keeps_time_increasing(video):
    source = open_source("webcam", device=str(video), realtime=False, loop=True)
    frames = []
    for frame in iter_frames(source, timeout=5.0):
        frames.append(frame)
        if len(frames) == 20:
            break
    status = source.status()
    source.stop()
    np.testing.assert_allclose([f.t for f in frames], np.arange(20) / 30.0, atol=1e-9)
    assert status.detail["passes"] == 1 and not status.finished


def test_the_capture_to_event_latency_is_measured_once_the_pipeline_handled_the_frame(video):
    source = open_source("webcam", device=str(video), realtime=False)
    frame = source.read(5.0)
    assert frame is not None
    assert source.status().detail["camera"]["capture_to_event_ms"]["p50"] is None
    time.sleep(0.02)
    source.frame_processed(frame)
    latency = source.status().detail["camera"]["capture_to_event_ms"]
    source.stop()
    assert latency["p50"] is not None and latency["p50"] >= 20.0


def test_a_missing_video_file_or_camera_is_a_clear_error(tmp_path, video):
    with pytest.raises(FileNotFoundError, match="no such video file"):
        open_source("webcam", device=str(tmp_path / "nope.mp4"))
    source = open_source("webcam", device=57)  # no camera has that index here
    source.start()
    deadline = time.monotonic() + 10.0
    while source.status().last_error is None and time.monotonic() < deadline:
        assert source.read(0.1) is None
    status = source.status()
    source.stop()
    assert not status.connected and status.frames == 0
    assert "no camera at index 57" in (status.last_error or "")


def _app(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    return subprocess.run(
        [sys.executable, "-m", "app", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_pointbot_record_writes_a_webcam_video_as_a_recording(video, tmp_path):
    out = tmp_path / "webcam.jsonl"
    done = _app("record", "--source", f"webcam:{video}", "--out", str(out), "--fast", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "recorded 12 frames" in done.stderr
    header = json.loads(out.read_text().splitlines()[0])
    assert header["format"] == "pointbot-frames" and header["joint_set"] == "kinect_v2"
    frames = list(read_recording(out))
    assert len(frames) == 12 and all(len(f.bodies) == 1 for f in frames)
    body = frames[5].bodies[0]
    assert body.tracking[Joint.HandRight] == TRACKED
    assert body.joints[Joint.Head, 1] > body.joints[Joint.SpineBase, 1] + 0.3

    missing = _app("record", "--source", "webcam:gone.mp4", "--out", str(out), cwd=tmp_path)
    assert missing.returncode == 2 and "no such video file" in missing.stderr
    no_camera = tmp_path / "none.jsonl"
    absent = _app("record", "--source", "webcam:57", "--out", str(no_camera), cwd=tmp_path)
    assert absent.returncode == 2 and "no camera at index 57" in absent.stderr
    assert not no_camera.exists()  # nothing recorded, no empty file left behind


def test_pointbot_serve_refuses_a_missing_video_with_its_name(tmp_path, video):
    done = _app("serve", "--source", "webcam:gone.mp4", "--port", "0", "--viser-port", "0",
                cwd=tmp_path)  # fmt: skip
    assert done.returncode == 1
    assert "webcam: no such video file: gone.mp4" in done.stderr
    assert "cannot serve" not in done.stderr
