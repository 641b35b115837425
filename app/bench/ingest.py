"""Ingest-to-event latency through a real server on loopback.

A producer sends skeleton frames as JSON text messages over ``WS /ws/frames`` (the path an
external tracker uses); a listener on ``WS /ws/events`` timestamps every ``pointing_started``.
The latency of one gesture is the time from sending the frame that completes the hold (the
frame whose ``t`` the event carries) to receiving that event, i.e. what the network, the
ingest queue, the pipeline thread, the event bus and the WebSocket push add *beyond the hold
time*. The recognizer is deterministic, so which frame completes each hold is known in advance
by running the same frames through a local :class:`~app.pipeline.recognizer.Recognizer`.

To measure many gestures in a short run, frames are sent faster than real time (``rate_hz``),
but each hold-completing frame is sent after a pause of one 30 Hz frame period, so it meets an
idle pipeline exactly as it would in a live 30 Hz stream. The server runs in this process (its
in-process start helper); the client runs in a child process, as a tracker would, and times
both ends on its own clock.
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

from app.config import PointbotConfig
from app.device.frame_format import encode_frame
from app.device.synthetic import SensorNoise, SyntheticPerson, VirtualOperator
from app.pipeline.events import PointingStarted, RobotPaused
from app.pipeline.recognizer import Recognizer
from app.pipeline.skeleton import Frame

FRAME_PERIOD_S = 1.0 / 30.0
HEADINGS = (0.0, 315.0, 270.0, 225.0, 135.0, 90.0, 45.0)


def gesture_stream(gestures: int, seed: int = 0) -> list[Frame]:
    """One person: short idle, a pointing gesture, and so on; Kinect-like noise."""
    operator = VirtualOperator(SyntheticPerson(body_id="1"), noise=SensorNoise(), seed=seed)
    rng = np.random.default_rng(seed)
    frames: list[Frame] = []
    t = 0.0
    for k in range(gestures):
        frames += operator.idle(0.5, t0=t)
        t = operator.next_t(t, 0.5)
        gesture = operator.point(
            HEADINGS[k % len(HEADINGS)],
            t0=t,
            speed_hand_height_m=float(rng.uniform(0.0, 0.3)),
            raise_s=0.6,
            hold_s=1.4,
            lower_s=0.5,
        )
        frames += gesture.frames
        t = gesture.t_next
    return frames


def detection_frames(frames: list[Frame], config: PointbotConfig) -> set[int]:
    """Indices of the frames at which the recognizer emits ``pointing_started``."""
    recognizer = Recognizer(config)
    return {
        i
        for i, frame in enumerate(frames)
        if any(isinstance(e, PointingStarted) for e in recognizer.process(frame))
    }


class _EventListener(threading.Thread):
    """Receives ``/ws/events`` and notes when each ``pointing_started`` arrived, by its ``t``."""

    def __init__(self, url: str) -> None:
        super().__init__(name="bench-events", daemon=True)
        from websockets.sync.client import connect

        self._ws = connect(url, max_size=None)
        self.arrivals: dict[float, float] = {}
        self.lock = threading.Lock()

    def run(self) -> None:
        from websockets.exceptions import ConnectionClosed

        try:
            for message in self._ws:
                now = time.perf_counter()
                record = json.loads(message)
                if record.get("type") == "pointing_started":
                    with self.lock:
                        self.arrivals.setdefault(round(float(record["t"]), 6), now)
        except ConnectionClosed:
            pass

    def close(self) -> None:
        self._ws.close()


def measure_client(url: str, gestures: int, rate_hz: float, seed: int = 0) -> dict[str, Any]:
    """The producer and listener against a running server at ``url`` (``ws://host:port``).

    Returns per-gesture latencies (s) and the counts; both clocks are this process's.
    """
    from websockets.sync.client import connect

    frames = gesture_stream(gestures, seed)
    lines = [encode_frame(f) for f in frames]
    triggers = detection_frames(frames, PointbotConfig())
    sent_at: dict[float, float] = {}
    listener = _EventListener(f"{url}/ws/events")
    listener.start()
    with connect(f"{url}/ws/frames", max_size=None) as producer:
        period = 1.0 / rate_hz
        next_due = time.perf_counter()
        for i, line in enumerate(lines):
            if i in triggers:
                time.sleep(FRAME_PERIOD_S)
                sent_at[round(frames[i].t, 6)] = time.perf_counter()
            else:
                delay = next_due - time.perf_counter()
                if delay > 0:
                    time.sleep(delay)
            producer.send(line)
            reply = json.loads(producer.recv())
            if "error" in reply:
                raise RuntimeError(f"server refused frame {i}: {reply}")
            next_due = max(next_due + period, time.perf_counter())
    deadline = time.perf_counter() + 2.0
    while time.perf_counter() < deadline:
        with listener.lock:
            if set(sent_at) <= set(listener.arrivals):
                break
        time.sleep(0.01)
    listener.close()
    listener.join(1.0)
    with listener.lock:
        arrivals = dict(listener.arrivals)
    return {
        "latencies_s": [arrivals[t] - sent for t, sent in sent_at.items() if t in arrivals],
        "expected_events": len(sent_at),
        "unexpected_events": len(set(arrivals) - set(sent_at)),
        "frames": len(frames),
    }


def _run_client(url: str, gestures: int, rate_hz: float, seed: int) -> dict[str, Any]:
    """:func:`measure_client` in a fresh interpreter: a tracker is its own process."""
    root = str(Path(__file__).resolve().parents[2])
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (root, env.get("PYTHONPATH")) if p)
    args = ["--url", url, "--gestures", str(gestures), "--rate", str(rate_hz), "--seed", str(seed)]
    completed = subprocess.run(
        [sys.executable, "-m", "app.bench.ingest", *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
        check=False,
    )
    if completed.returncode != 0:
        raise RuntimeError(f"ingest benchmark client failed: {completed.stderr.strip()[-2000:]}")
    return json.loads(completed.stdout)


def bench_ingest_latency(
    gestures: int = 100, rate_hz: float = 300.0, seed: int = 0, gc_freeze: bool = False
) -> dict:
    """``{"p50_ms", "p99_ms", "max_ms", "mean_ms", "gestures", "matched", ...}``.

    ``gc_freeze=True`` is a diagnosis, not the product: it moves everything alive after the
    server started into the garbage collector's permanent generation (``gc.freeze()``), which
    shows how much of the tail is full collections pausing the server's threads.
    """
    from app.server import start_server

    config = PointbotConfig()
    with tempfile.TemporaryDirectory(prefix="pointbot-bench-") as tmp:
        server = start_server(config, "ingest", viser_port=None, recordings_dir=tmp)
        if gc_freeze:
            gc.freeze()
        try:
            client = _run_client(server.ws_url, gestures, rate_hz, seed)
            # The server's /ws/events handler notices a closed client only when it next sends;
            # one last event lets it finish cleanly instead of being cancelled at shutdown.
            server.runtime.bus.publish(RobotPaused(t=None))
            time.sleep(0.05)
            input_errors = server.runtime.input_errors.as_dict()
        finally:
            server.stop()
            if gc_freeze:
                gc.unfreeze()
    latencies = np.array(client["latencies_s"])
    if latencies.size == 0:
        raise RuntimeError("no pointing_started arrived on /ws/events")
    ms = latencies * 1000.0
    return {
        "p50_ms": round(float(np.percentile(ms, 50)), 3),
        "p99_ms": round(float(np.percentile(ms, 99)), 3),
        "max_ms": round(float(ms.max()), 3),
        "mean_ms": round(float(ms.mean()), 3),
        "gestures": gestures,
        "expected_events": client["expected_events"],
        "matched": int(latencies.size),
        "unexpected_events": client["unexpected_events"],
        "frames": client["frames"],
        "rate_hz": rate_hz,
        "hold_s": config.detection.hold_s,
        "gc_frozen": gc_freeze,
        "input_errors": input_errors,
        "load_avg_1min": round(os.getloadavg()[0], 2),  # others on the machine skew timing
    }


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="The ingest benchmark's client (a child).")
    parser.add_argument("--url", required=True)
    parser.add_argument("--gestures", type=int, default=100)
    parser.add_argument("--rate", type=float, default=300.0)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    print(json.dumps(measure_client(args.url, args.gestures, args.rate, args.seed)))


if __name__ == "__main__":
    main()
