"""``pointbot serve`` as a user runs it: a real process, real ports, real signals."""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest

from tests.server_support import WAIT_S

REPO = Path(__file__).resolve().parents[2]


def _serve(*args: str, cwd: Path) -> subprocess.Popen[str]:
    env = {**os.environ, "PYTHONPATH": str(REPO), "PYTHONUNBUFFERED": "1"}
    return subprocess.Popen(
        [sys.executable, "-m", "app", "serve", *args],
        cwd=cwd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


def _urls(process: subprocess.Popen[str]) -> tuple[str, str, list[str]]:
    lines: list[str] = []
    api = viser = None
    deadline = time.monotonic() + WAIT_S
    assert process.stdout is not None
    while time.monotonic() < deadline:
        line = process.stdout.readline()
        if not line:
            break
        lines.append(line)
        if m := re.search(r"API and landing page\s+(http://\S+?)/?$", line):
            api = m.group(1)
        if m := re.search(r"3D view \(viser\)\s+(http://\S+)", line):
            viser = m.group(1)
        if "Ctrl-C stops" in line:
            break
    assert api and viser, "".join(lines)
    return api, viser, lines


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_serve_prints_the_real_ports_and_stops_on_a_signal(sig, tmp_path):
    # Hold the requested viser port so viser must move: the printed URL must say where to.
    blocker = socket.socket()
    blocker.bind(("127.0.0.1", 0))
    blocker.listen()
    taken = blocker.getsockname()[1]
    process = _serve("--port", "0", "--viser-port", str(taken), cwd=tmp_path)
    try:
        api, viser, lines = _urls(process)
        viser_port = int(viser.rsplit(":", 1)[1])
        assert viser_port != taken
        assert any(f"(port {taken} was taken)" in line for line in lines)
        with httpx.Client(timeout=WAIT_S, trust_env=False) as client:
            info = client.get(f"{api}/api/info").json()
            assert info["viser_url"] == viser and info["source"] == "synthetic"
            page = client.get(viser)
            assert page.status_code == 200 and "<html" in page.text.lower()
            assert client.get(f"{api}/").status_code == 200
        started = time.monotonic()
        process.send_signal(sig)
        output, _ = process.communicate(timeout=WAIT_S)
        elapsed = time.monotonic() - started
    finally:
        blocker.close()
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == 0, output
    assert "pointbot stopped." in output
    # The ports are free again.
    for port in (int(api.rsplit(":", 1)[1]), viser_port):
        probe = socket.socket()
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        probe.bind(("127.0.0.1", port))
        probe.close()
    print(f"{sig.name}: stopped in {elapsed:.2f} s")


def test_serve_refuses_unknown_sources_and_replay_without_a_file(tmp_path):
    bad = _serve("--source", "webcam", cwd=tmp_path)
    out, _ = bad.communicate(timeout=WAIT_S)
    assert bad.returncode != 0 and "unknown source 'webcam'" in out
    replay = _serve("--source", "replay", cwd=tmp_path)
    out, _ = replay.communicate(timeout=WAIT_S)
    assert replay.returncode != 0 and "--file" in out


def test_serve_replays_a_recording(tmp_path):
    from app.device.frame_format import encode_frame, encode_header
    from tests.server_support import gesture

    path = tmp_path / "one.jsonl"
    frames = gesture(180.0 - 45.0).frames
    path.write_text("\n".join([encode_header(), *map(encode_frame, frames)]) + "\n")
    process = _serve(
        "--source", "replay", "--file", str(path), "--port", "0", "--viser-port", "0", cwd=tmp_path
    )
    try:
        api, _, _ = _urls(process)
        with httpx.Client(timeout=WAIT_S, trust_env=False) as client:
            deadline = time.monotonic() + WAIT_S
            while True:
                events = client.get(f"{api}/api/events", params={"limit": 1000}).json()["events"]
                started = [e for e in events if e["type"] == "pointing_started"]
                if started or time.monotonic() > deadline:
                    break
                time.sleep(0.1)
            assert started and started[0]["compass"] == "SE"
            health = client.get(f"{api}/api/health").json()
            assert health["source"] == "replay"
            assert health["source_status"]["name"] == "replay:one.jsonl"
    finally:
        process.send_signal(signal.SIGINT)
        process.communicate(timeout=WAIT_S)


def test_serve_takes_the_replay_source_spec(tmp_path):
    from app.device.frame_format import encode_frame, encode_header
    from tests.server_support import gesture

    path = tmp_path / "two.jsonl"
    path.write_text("\n".join([encode_header(), *map(encode_frame, gesture(90.0).frames)]) + "\n")
    process = _serve("--source", f"replay:{path}", "--port", "0", "--viser-port", "0", cwd=tmp_path)
    try:
        api, _, _ = _urls(process)
        with httpx.Client(timeout=WAIT_S, trust_env=False) as client:
            health = client.get(f"{api}/api/health").json()
            assert health["source"] == "replay"
            assert health["source_status"]["name"] == "replay:two.jsonl"
    finally:
        process.send_signal(signal.SIGINT)
        process.communicate(timeout=WAIT_S)
