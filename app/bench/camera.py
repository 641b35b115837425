"""The webcam source on a 640×480 video, on one core: throughput and capture → event latency.

The video is made here from a real photograph (NASA's public-domain portrait of Eileen Collins,
shipped in ``app/bench/media``), swaying a few pixels from frame to frame so that MediaPipe
tracks a moving person as it would in a webcam stream. The process is pinned to one core
(``sched_setaffinity``), so the capture thread (decode, pose, mapping) and the pipeline thread
(the recognizer) share it, as they would on a small robot computer.

Two runs:

- ``throughput``: every frame, as fast as possible (``realtime=False``): frames per second from
  the first frame read to the last one processed by the recognizer, and the CPU time per frame
  (all threads; on the one core, 1000 / ``cpu_ms_per_frame`` is the rate an otherwise idle core
  reaches, whatever else the machine runs);
- ``live``: the video played at its 30 fps as a camera would deliver it; capture → event is the
  time from the frame's due instant to the recognizer having processed it (what a person
  pointing waits for beyond the gesture's hold), and frames the source had to skip are counted.

The machine's one-minute load average before and after is part of the result: on a shared
machine other processes take the core too, and the figures are only comparable at similar load.
"""

from __future__ import annotations

import math
import os
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from app.config import PointbotConfig
from app.pipeline.recognizer import Recognizer

MEDIA = Path(__file__).resolve().parent / "media" / "astronaut_640x480.jpg"
FPS = 30.0
FRAMES = 300


def make_video(path: Path, frames: int = FRAMES, fps: float = FPS) -> Path:
    """A 640×480 MJPEG video of the bench photo swaying ±8 px sideways (period 2 s)."""
    import cv2  # type: ignore[import-not-found]

    image = cv2.imread(str(MEDIA))
    if image is None:
        raise FileNotFoundError(f"bench image missing: {MEDIA}")
    height, width = image.shape[:2]
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"MJPG"), fps, (width, height))
    for i in range(frames):
        shift = 8.0 * math.sin(2 * math.pi * i / (2 * fps))
        matrix = np.array([[1.0, 0.0, shift], [0.0, 1.0, 0.0]], dtype=np.float32)
        writer.write(
            cv2.warpAffine(image, matrix, (width, height), borderMode=cv2.BORDER_REPLICATE)
        )
    writer.release()
    return path


@contextmanager
def one_core() -> Iterator[int]:
    """Pins this process (all its threads) to one core for the duration."""
    allowed = os.sched_getaffinity(0)
    core = min(allowed)
    os.sched_setaffinity(0, {core})
    try:
        yield core
    finally:
        os.sched_setaffinity(0, allowed)


def _run(video: Path, realtime: bool) -> dict[str, Any]:
    from app.device.camera.capture import LatencyMeter
    from app.device.camera.webcam import WebcamSource
    from app.device.source import iter_frames

    source = WebcamSource(video, realtime=realtime)
    source.capture_to_event = LatencyMeter(window=100_000)
    source.capture_to_frame = LatencyMeter(window=100_000)
    recognizer = Recognizer(PointbotConfig())
    frames = with_person = 0
    started: float | None = None
    cpu_started = 0.0
    for frame in iter_frames(source, timeout=1.0):
        if started is None:
            started, cpu_started = time.perf_counter(), time.process_time()
        recognizer.process(frame)
        source.frame_processed(frame)
        frames += 1
        with_person += bool(frame.bodies)
    elapsed = time.perf_counter() - (started or time.perf_counter())
    cpu_s = time.process_time() - cpu_started
    status = source.status()
    source.stop()
    event_ms = source.capture_to_event.values()
    frame_ms = source.capture_to_frame.values()
    return {
        "frames": frames,
        "frames_with_person": with_person,
        "frames_dropped": status.frames_dropped,
        "frames_per_s": round((frames - 1) / elapsed, 1) if frames > 1 and elapsed > 0 else 0.0,
        "cpu_ms_per_frame": round(cpu_s / (frames - 1) * 1000.0, 2) if frames > 1 else None,
        "capture_to_frame_ms": _percentiles(frame_ms),
        "capture_to_event_ms": _percentiles(event_ms),
        "errors": status.errors,
        "last_error": status.last_error,
    }


def _percentiles(values: np.ndarray) -> dict[str, float | None]:
    if values.size == 0:
        return {"p50": None, "p95": None, "p99": None, "max": None}
    return {
        name: round(float(np.percentile(values, q)), 1)
        for name, q in (("p50", 50), ("p95", 95), ("p99", 99), ("max", 100))
    }


def bench_camera() -> dict[str, Any]:
    try:
        from app.device.camera.pose import bundled_models, require_mediapipe

        require_mediapipe()
        import cv2  # type: ignore[import-not-found]  # noqa: F401
    except (ImportError, RuntimeError) as error:
        return {"skipped": str(error)}
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as folder, one_core() as core:
        video = make_video(Path(folder) / "bench_640x480.avi")
        throughput = _run(video, realtime=False)
        live = _run(video, realtime=True)
    return {
        "model": "mediapipe pose full",
        "bundled_models": list(bundled_models()),
        "video": f"640x480 MJPEG, {FRAMES} frames at {FPS:.0f} fps (real photo, swaying)",
        "core": core,
        "load_average_1min": [round(load_before, 2), round(os.getloadavg()[0], 2)],
        "throughput": throughput,
        "live": live,
        "target": ">= 30 frames/s, capture -> event < 100 ms",
    }
