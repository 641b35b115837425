"""The server's CPU cost of the viser scene at 30 Hz with 6 bodies: nobody watching, and a browser.

A real server (the in-process start helper: pipeline thread, uvicorn, viser, the scene's render
thread) replays a 6-person recording in real time at 30 Hz, three times over equal windows:

- ``server_cpu_share_without_scene``: no viser at all (the baseline);
- ``server_cpu_share_no_client``: viser and the scene running, no browser connected;
- ``server_cpu_share_with_scene``: a real headless Chromium (Debian's, driven by Playwright in a
  separate process, so the browser's and its driver's work is not counted) showing the 3D view.

Each figure is the server process's CPU time over the window divided by the window: the share
of one core. ``cpu_share`` is the Chromium run minus the baseline, the cost of streaming the
scene to a browser (target under 20 %). The browser process counts the WebSocket frames it
received, so ``client_messages`` and ``client_mb`` show that the stream really flowed. The
per-thread breakdown (from ``/proc/self/task``) shows where the time goes: the render thread
builds the updates, viser's event-loop thread serialises and sends them.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import subprocess
import sys
import tempfile
import textwrap
import threading
import time
from pathlib import Path
from typing import Any

from app.config import PointbotConfig

CHROMIUM = os.environ.get("POINTBOT_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
CHROMIUM_FLAGS = (
    "--headless=new",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
)

#: The browser client: opens the viser page in headless Chromium, counts the WebSocket frames
#: the page receives, and prints the totals when terminated.
_CLIENT = textwrap.dedent(
    """
    import signal, sys, threading
    from playwright.sync_api import sync_playwright

    url, chromium, flags = sys.argv[1], sys.argv[2], sys.argv[3:]
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    counts = [0, 0]

    def on_frame(payload):
        counts[0] += 1
        counts[1] += len(payload)

    def on_socket(ws):
        ws.on("framereceived", on_frame)

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=flags)
        page = browser.new_page()
        page.on("websocket", on_socket)
        page.goto(url, timeout=120_000)
        print("connected", flush=True)
        while not stop.is_set():
            page.wait_for_timeout(200)
        print(counts[0], counts[1], flush=True)
        browser.close()
    """
)


def _thread_cpu_s() -> dict[str, float]:
    """CPU seconds (user + system) per live Python thread, by thread name (Linux only)."""
    tick = os.sysconf("SC_CLK_TCK")
    result: dict[str, float] = {}
    for thread in threading.enumerate():
        native = getattr(thread, "native_id", None)
        try:
            stat = Path(f"/proc/self/task/{native}/stat").read_text()
        except (OSError, TypeError):
            continue
        fields = stat.rsplit(")", 1)[1].split()
        cpu = (int(fields[11]) + int(fields[12])) / tick
        result[thread.name] = result.get(thread.name, 0.0) + cpu
    return result


def _stop_client(client: subprocess.Popen[str] | None) -> tuple[int, int]:
    """Stops the browser client; returns the (messages, bytes) it received."""
    if client is None:
        return 0, 0
    client.terminate()
    try:
        out, _ = client.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        client.kill()
        return 0, 0
    try:
        messages, received = (int(v) for v in out.split()[-2:])
    except ValueError:
        return 0, 0
    return messages, received


def _measure(
    recording: Path, mode: str, window_s: float, warmup_s: float, tmp: str
) -> dict[str, Any]:
    """One window; ``mode`` is ``"base"`` (no viser), ``"no_client"`` or ``"browser"``."""
    # viser prints a banner and a goodbye on stdout; `pointbot bench --json` owns stdout.
    with contextlib.redirect_stdout(sys.stderr):
        server = _start(recording, mode != "base", tmp)
        return _measure_running(server, mode, window_s, warmup_s)


def _start(recording: Path, with_scene: bool, tmp: str) -> Any:
    from app.server import start_server

    return start_server(
        PointbotConfig(),
        "replay",
        file=recording,
        viser_port=0 if with_scene else None,
        realtime=True,
        recordings_dir=tmp,
    )


def _start_browser(server: Any, timeout_s: float = 90.0) -> subprocess.Popen[str]:
    """Opens the viser page in headless Chromium and waits until viser counts it as a client."""
    if not Path(CHROMIUM).exists():
        raise RuntimeError(f"no Chromium at {CHROMIUM} (set POINTBOT_CHROMIUM)")
    client = subprocess.Popen(
        [sys.executable, "-c", _CLIENT, f"http://127.0.0.1:{server.viser_port}", CHROMIUM]
        + list(CHROMIUM_FLAGS),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert client.stdout is not None
    if client.stdout.readline().strip() != "connected":
        client.kill()
        _, err = client.communicate(timeout=10)
        raise RuntimeError(f"the browser client failed: {err.strip()[-2000:]}")
    deadline = time.monotonic() + timeout_s
    while not server.viser.get_clients():
        if time.monotonic() > deadline:
            _stop_client(client)
            raise RuntimeError("Chromium opened the page but never connected to viser")
        time.sleep(0.1)
    return client


def _measure_running(server: Any, mode: str, window_s: float, warmup_s: float) -> dict:
    client: subprocess.Popen[str] | None = None
    try:
        if mode == "browser":
            client = _start_browser(server)
        time.sleep(warmup_s)
        scene = server.scene
        rendered_before = scene.rendered if scene is not None else 0
        threads_before = _thread_cpu_s()
        cpu_before, wall_before = time.process_time(), time.perf_counter()
        time.sleep(window_s)
        cpu = time.process_time() - cpu_before
        wall = time.perf_counter() - wall_before
        threads_after = _thread_cpu_s()
        rendered = (scene.rendered - rendered_before) if scene is not None else 0
        frames = server.runtime.stats.frames
        stats = scene.stats() if scene is not None else {}
    finally:
        client_counts = _stop_client(client)
        server.stop()
    per_thread = {
        name: round(threads_after[name] - threads_before.get(name, 0.0), 3)
        for name in threads_after
        if threads_after[name] - threads_before.get(name, 0.0) > 0
    }
    return {
        "cpu_s": cpu,
        "wall_s": wall,
        "rendered": rendered,
        "frames": frames,
        "client_messages": client_counts[0],
        "client_bytes": client_counts[1],
        "skipped": stats.get("skipped", 0),
        "bodies_drawn": stats.get("bodies_drawn", 0),
        "clients": stats.get("clients", 0),
        "threads_cpu_s": per_thread,
    }


def bench_scene(window_s: float = 10.0, warmup_s: float = 2.0, bodies: int = 6) -> dict:
    """``{"cpu_share", "server_cpu_share_no_client", "rendered_hz", ...}``: shares of a core.

    ``client_messages`` and ``client_mb`` are the browser's totals over its whole connection
    (the initial scene included), showing that the stream really flowed.
    """
    from app.bench.replay import write_recording

    with tempfile.TemporaryDirectory(prefix="pointbot-bench-") as tmp:
        recording = Path(tmp) / "six.jsonl"
        write_recording(recording, seconds=window_s + warmup_s + 30.0, bodies=bodies)
        base = _measure(recording, "base", window_s, warmup_s, tmp)
        idle = _measure(recording, "no_client", window_s, warmup_s, tmp)
        scene = _measure(recording, "browser", window_s, warmup_s, tmp)
    base_share = base["cpu_s"] / base["wall_s"]
    extra_cpu = scene["cpu_s"] / scene["wall_s"] - base_share
    rendered_hz = scene["rendered"] / scene["wall_s"]
    return {
        "cpu_share": round(extra_cpu, 4),
        "cpu_ms_per_frame": round(extra_cpu / rendered_hz * 1000.0, 3) if rendered_hz else None,
        "rendered_hz": round(rendered_hz, 2),
        "rendered_hz_no_client": round(idle["rendered"] / idle["wall_s"], 2),
        "skipped_frames": scene["skipped"],
        "bodies": bodies,
        "bodies_drawn": scene["bodies_drawn"],
        "client": "headless Chromium",
        "client_messages": scene["client_messages"],
        "client_mb": round(scene["client_bytes"] / 1e6, 3),
        "server_cpu_share_with_scene": round(scene["cpu_s"] / scene["wall_s"], 4),
        "server_cpu_share_no_client": round(idle["cpu_s"] / idle["wall_s"], 4),
        "server_cpu_share_without_scene": round(base_share, 4),
        "threads_cpu_share_with_scene": _shares(scene),
        "threads_cpu_share_no_client": _shares(idle),
        "window_s": window_s,
        "load_avg_1min": round(os.getloadavg()[0], 2),  # others on the machine skew timing
    }


def _shares(run: dict[str, Any]) -> dict[str, float]:
    return {
        name: round(cpu / run["wall_s"], 4)
        for name, cpu in sorted(run["threads_cpu_s"].items(), key=lambda kv: -kv[1])
    }
