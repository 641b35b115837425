"""A full disk while recording: the recording ends cleanly, keeps what it wrote, and replays.

The disk is made "full" for real: ``pointbot serve`` runs with a file-size limit
(RLIMIT_FSIZE), so the kernel refuses writes beyond it with EFBIG, as it would refuse them with
ENOSPC on a full disk (Python ignores SIGXFSZ, so the write fails instead of killing it).
"""

from __future__ import annotations

import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import httpx

from app.device.frame_format import read_frames
from tests.server_support import WAIT_S, frame_objects, gesture

REPO = Path(__file__).resolve().parents[2]
LIMIT_BYTES = 100_000
JSON = {"content-type": "application/json"}


def _limited() -> None:
    resource.setrlimit(resource.RLIMIT_FSIZE, (LIMIT_BYTES, LIMIT_BYTES))


def _serve(recordings: Path) -> tuple[subprocess.Popen[str], str]:
    command = [sys.executable, "-m", "app", "serve", "--source", "ingest", "--port", "0"]
    command += ["--viser-port", "0", "--recordings", str(recordings)]
    child = subprocess.Popen(
        command,
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_limited,
    )
    assert child.stdout is not None
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        line = child.stdout.readline()
        if "API and landing page" in line:
            return child, line.split()[-1].rstrip("/")
        if not line and child.poll() is not None:
            break
    child.kill()
    raise AssertionError(
        f"pointbot serve did not start: {child.stderr.read() if child.stderr else ''}"
    )


def test_a_full_disk_stops_the_recording_cleanly_and_it_replays(tmp_path: Path) -> None:
    child, api = _serve(tmp_path)
    try:
        with httpx.Client(base_url=api, trust_env=False, timeout=WAIT_S, headers=JSON) as client:
            started = client.post("/api/recordings/start?name=full").json()
            assert started["recording"] is True
            frames = frame_objects(gesture(0.0).frames + gesture(90.0, t0=10.0).frames)
            for frame in frames:  # one at a time, so the pipeline records each
                assert client.post("/api/frames", json=frame).status_code == 200
            deadline = time.monotonic() + WAIT_S
            while (status := client.get("/api/recordings/status").json())["recording"]:
                assert time.monotonic() < deadline, "the recording never failed"
                time.sleep(0.05)
            assert status["error"] == "recording_failed"
            assert "File too large" in status["message"]
            kept = status["frames"]
            assert 0 < kept < len(frames)
            events = client.get("/api/events?limit=1000").json()["events"]
            failed = [e for e in events if e["type"] == "recording_failed"]
            assert len(failed) == 1 and failed[0]["frames"] == kept
            assert failed[0]["path"].endswith("full.jsonl")
            health = client.get("/api/health").json()
            assert health["loop_errors"] == 0 and health["running"]
            assert health["input_errors"]["counts"]["recording"] == 1
            # Start and stop keep working (a new file has room again under the limit).
            again = client.post("/api/recordings/start?name=again")
            assert again.status_code == 200 and again.json()["recording"] is True
            stopped = client.post("/api/recordings/stop")
            assert stopped.status_code == 200 and stopped.json()["recording"] is False
        child.send_signal(signal.SIGTERM)
        assert child.wait(WAIT_S) == 0
        _, stderr = child.communicate(timeout=WAIT_S)
        assert "Traceback" not in stderr
    finally:
        if child.poll() is None:
            child.kill()
    # What was written replays: every complete line, the cut-off one skipped with a warning.
    warnings: list[str] = []
    replayed = list(read_frames(tmp_path / "full.jsonl", on_warning=warnings.append))
    assert len(replayed) == kept
    assert len(warnings) <= 1
    assert (tmp_path / "full.jsonl").stat().st_size <= LIMIT_BYTES
