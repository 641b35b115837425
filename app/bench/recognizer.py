"""Recognizer throughput and per-frame latency, streaming one frame at a time.

The stream is realistic rather than trivial: synthetic people with Kinect-sized sensor noise,
pointing now and then and standing idle in between, so the filter, the plausibility checks and
every phase of the detector are exercised.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from app.config import PointbotConfig
from app.device.synthetic import BODY_PRESETS, Placement, SensorNoise, SyntheticPerson
from app.device.synthetic.operator import VirtualOperator
from app.pipeline.recognizer import Recognizer
from app.pipeline.skeleton import Frame

HEADINGS = (0.0, 45.0, 90.0, 270.0, 315.0, 30.0, 300.0)


def synthetic_stream(bodies: int, seconds: float, seed: int = 0) -> list[Frame]:
    """``bodies`` people side by side, each pointing and idling, merged into shared frames."""
    per_body: list[list[Frame]] = []
    shapes = list(BODY_PRESETS.values())
    for i in range(bodies):
        person = SyntheticPerson(
            body_id=str(i + 1),
            shape=shapes[i % len(shapes)],
            placement=Placement(x_m=(i - (bodies - 1) / 2) * 0.8, z_m=2.5 + 0.3 * (i % 2)),
        )
        operator = VirtualOperator(person, noise=SensorNoise(), seed=seed + i)
        frames: list[Frame] = []
        t = 0.0
        k = 0
        while t < seconds:
            frames += operator.idle(1.0 + 0.5 * (i % 3), t0=t)
            t = operator.next_t(t, 1.0 + 0.5 * (i % 3))
            gesture = operator.point(
                HEADINGS[(k + i) % len(HEADINGS)], t0=t, speed_hand_height_m=0.0
            )
            frames += gesture.frames
            t = gesture.t_next
            k += 1
        per_body.append(frames)
    count = min(len(f) for f in per_body)
    return [
        Frame(per_body[0][k].t, tuple(b for frames in per_body for b in frames[k].bodies))
        for k in range(count)
    ]


#: Passes over the stream per body count. The machine is shared: another job's burst slows
#: whichever pass it lands in, so throughput is the fastest pass (the median is reported too).
PASSES = 5


def bench_recognizer(
    config: PointbotConfig | None = None, seconds: float = 120.0, passes: int = PASSES
) -> dict:
    """``{"bodies_1": {...}, "bodies_6": {...}}`` with frames_per_s, p50_us, p99_us.

    Each pass replays the whole stream through a fresh recognizer state. The passes of the two
    body counts take turns (1, 6, 1, 6, ...), so that a burst of another job on this shared
    machine falls on both rather than on one, and their ratio compares like with like.
    ``frames_per_s`` is the fastest pass and ``frames_per_s_median`` the median one; the latency
    percentiles are over every frame of every pass, so they keep the machine's bursts. The
    garbage collector stays on: a user's process runs with it, pauses included.
    """
    counts = (1, 6)
    streams = {bodies: synthetic_stream(bodies, seconds) for bodies in counts}
    recognizers = {bodies: Recognizer(config or PointbotConfig()) for bodies in counts}
    for bodies in counts:
        for frame in streams[bodies][:30]:  # warm up caches and lazily created state
            recognizers[bodies].process(frame)
    latencies = {bodies: np.empty((passes, len(streams[bodies]))) for bodies in counts}
    totals: dict[int, list[float]] = {bodies: [] for bodies in counts}
    clock = time.perf_counter
    for p in range(passes):
        for bodies in counts:
            recognizer, row = recognizers[bodies], latencies[bodies][p]
            recognizer.reset()
            start = clock()
            for i, frame in enumerate(streams[bodies]):
                before = clock()
                recognizer.process(frame)
                row[i] = clock() - before
            totals[bodies].append(clock() - start)
    results = {}
    for bodies in counts:
        frames = len(streams[bodies])
        results[f"bodies_{bodies}"] = {
            "frames": frames,
            "frames_per_s": round(frames / min(totals[bodies]), 1),
            "frames_per_s_median": round(frames / statistics.median(totals[bodies]), 1),
            "p50_us": round(float(np.percentile(latencies[bodies], 50)) * 1e6, 1),
            "p99_us": round(float(np.percentile(latencies[bodies], 99)) * 1e6, 1),
            "passes": passes,
            "gc": "on",
        }
    return results
