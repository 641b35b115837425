"""The server's CPU cost of streaming the viser scene at 30 Hz with 6 bodies.

A real server (the in-process start helper: pipeline thread, uvicorn, viser, the scene's render
thread) replays a 6-person recording in real time at 30 Hz. One viser client, in a separate
process so its decoding is not counted, connects to the viser port and drains every message, as
a browser tab would. The scene's cost is the server process's CPU time over a measurement
window *minus* the same server's CPU time without viser over an equal window, divided by the
window: the share of one core that streaming the scene takes (target under 20 %). The per-thread
breakdown (from ``/proc/self/task``) shows where it goes: the render thread builds the updates,
viser's event-loop thread serialises and sends them.
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys
import tempfile
import textwrap
import threading
import time
from pathlib import Path
from typing import Any

from app.config import PointbotConfig

#: The viser client: connects with viser's version subprotocol and drains messages until killed.
_CLIENT = textwrap.dedent(
    """
    import signal, sys
    from websockets.sync.client import connect

    def finish(*_):
        raise SystemExit(0)

    signal.signal(signal.SIGTERM, finish)
    url, protocol = sys.argv[1], sys.argv[2]
    messages = received = 0
    try:
        with connect(url, subprotocols=[protocol], max_size=None, open_timeout=10) as ws:
            print("connected", flush=True)
            for message in ws:
                messages += 1
                received += len(message)
    finally:
        print(messages, received, flush=True)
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
    """Stops the viser client; returns the (messages, bytes) it received."""
    if client is None:
        return 0, 0
    client.terminate()
    try:
        out, _ = client.communicate(timeout=5)
    except subprocess.TimeoutExpired:
        client.kill()
        return 0, 0
    try:
        messages, received = (int(v) for v in out.split()[-2:])
    except ValueError:
        return 0, 0
    return messages, received


def _measure(
    recording: Path, with_scene: bool, window_s: float, warmup_s: float, tmp: str
) -> dict[str, Any]:

    # viser prints a banner and a goodbye on stdout; `pointbot bench --json` owns stdout.
    with contextlib.redirect_stdout(sys.stderr):
        server = _start(recording, with_scene, tmp)
        return _measure_running(server, with_scene, window_s, warmup_s)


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


def _measure_running(server: Any, with_scene: bool, window_s: float, warmup_s: float) -> dict:
    client: subprocess.Popen[str] | None = None
    try:
        if with_scene:
            import viser

            client = subprocess.Popen(
                [
                    sys.executable,
                    "-c",
                    _CLIENT,
                    f"ws://127.0.0.1:{server.viser_port}",
                    f"viser-v{viser.__version__}",
                ],
                stdout=subprocess.PIPE,
                stderr=subprocess.PIPE,
                text=True,
            )
            assert client.stdout is not None
            if client.stdout.readline().strip() != "connected":
                raise RuntimeError(
                    f"viser client failed: {client.stderr.read() if client.stderr else ''}"
                )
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
        "threads_cpu_s": per_thread,
    }


def bench_scene(window_s: float = 10.0, warmup_s: float = 2.0, bodies: int = 6) -> dict:
    """``{"cpu_share", "cpu_ms_per_frame", "rendered_hz", ...}``: the scene's share of a core.

    ``client_messages`` and ``client_mb`` are the viser client's totals over its whole
    connection (the initial scene included), showing that the stream really flowed.
    """
    from app.bench.replay import write_recording

    with tempfile.TemporaryDirectory(prefix="pointbot-bench-") as tmp:
        recording = Path(tmp) / "six.jsonl"
        write_recording(recording, seconds=window_s + warmup_s + 5.0, bodies=bodies)
        base = _measure(recording, False, window_s, warmup_s, tmp)
        scene = _measure(recording, True, window_s, warmup_s, tmp)
    extra_cpu = scene["cpu_s"] / scene["wall_s"] - base["cpu_s"] / base["wall_s"]
    rendered_hz = scene["rendered"] / scene["wall_s"]
    return {
        "cpu_share": round(extra_cpu, 4),
        "cpu_ms_per_frame": round(extra_cpu / rendered_hz * 1000.0, 3) if rendered_hz else None,
        "rendered_hz": round(rendered_hz, 2),
        "skipped_frames": scene["skipped"],
        "bodies": bodies,
        "bodies_drawn": scene["bodies_drawn"],
        "client_messages": scene["client_messages"],
        "client_mb": round(scene["client_bytes"] / 1e6, 3),
        "server_cpu_share_with_scene": round(scene["cpu_s"] / scene["wall_s"], 4),
        "server_cpu_share_without_scene": round(base["cpu_s"] / base["wall_s"], 4),
        "threads_cpu_share_with_scene": {
            name: round(cpu / scene["wall_s"], 4)
            for name, cpu in sorted(scene["threads_cpu_s"].items(), key=lambda kv: -kv[1])
        },
        "window_s": window_s,
        "load_avg_1min": round(os.getloadavg()[0], 2),  # others on the machine skew timing
    }
