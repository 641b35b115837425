"""What one frame costs the server: the pipeline step and the scene update, for N bodies.

For ``pointbot bench``: :func:`measure_scene_cost` runs frames of ``bodies`` synthetic people
(each pointing now and then) through a real :class:`~app.live.runtime.Runtime` and a real
:class:`~app.scene.view.SceneView` on a real viser server, timing the two halves separately; a
frame must fit in the source's frame period (33 ms at 30 Hz) with room to spare, or the view
would fall behind. Browsers are not connected: their cost is theirs, and viser sends each
client its messages from its own event-loop thread.
"""

from __future__ import annotations

import tempfile
import time
from typing import Any

import numpy as np

from app.config import PointbotConfig
from app.device.ingest import IngestSource
from app.device.synthetic import Placement, SensorNoise, SyntheticPerson, VirtualOperator
from app.live.robot_link import SimulationLink
from app.live.runtime import Runtime
from app.pipeline.skeleton import Frame


def synthetic_crowd(bodies: int, frames: int, fps: float = 30.0, seed: int = 0) -> list[Frame]:
    """``frames`` frames of ``bodies`` people side by side, each pointing in turn, with noise."""
    streams = []
    for i in range(bodies):
        person = SyntheticPerson(
            body_id=str(i + 1), placement=Placement(x_m=-1.5 + 3.0 * i / max(bodies - 1, 1))
        )
        operator = VirtualOperator(person, fps=fps, noise=SensorNoise(), seed=seed + i)
        stream: list[Frame] = []
        t = 0.0
        k = 0
        while len(stream) < frames:
            gesture = operator.point((45.0 * (i + k)) % 360.0 if (i + k) % 8 != 4 else 0.0, t0=t)
            stream += gesture.frames
            stream += operator.idle(0.5 + 0.3 * i, gesture.t_next)
            t = operator.next_t(gesture.t_next, 0.5 + 0.3 * i)
            k += 1
        streams.append(stream[:frames])
    return [Frame(k / fps, tuple(b for s in streams for b in s[k].bodies)) for k in range(frames)]


def measure_scene_cost(bodies: int = 6, frames: int = 300, fps: float = 30.0) -> dict[str, Any]:
    """Times ``frames`` pipeline steps and scene updates with ``bodies`` people; JSON-able."""
    import viser

    from app.scene.view import SceneView

    crowd = synthetic_crowd(bodies, frames, fps)
    config = PointbotConfig()
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            runtime = Runtime(config, IngestSource(), SimulationLink(config), recordings_dir=tmp)
            view = SceneView(server, runtime)
            pipeline, draw = [], []
            for frame in crowd:
                started = time.perf_counter()
                runtime.process_frame(frame)
                middle = time.perf_counter()
                view.draw(runtime.snapshot)
                done = time.perf_counter()
                pipeline.append((middle - started) * 1000.0)
                draw.append((done - middle) * 1000.0)
    finally:
        server.stop()
    total = np.add(pipeline, draw)
    budget = 1000.0 / fps
    return {
        "bodies": bodies,
        "frames": frames,
        "budget_ms": round(budget, 3),
        "pipeline_ms_mean": round(float(np.mean(pipeline)), 3),
        "pipeline_ms_p95": round(float(np.percentile(pipeline, 95)), 3),
        "scene_ms_mean": round(float(np.mean(draw)), 3),
        "scene_ms_p95": round(float(np.percentile(draw, 95)), 3),
        "frame_ms_max": round(float(total.max()), 3),
        "share_of_budget_p95": round(float(np.percentile(total, 95)) / budget, 4),
        "bodies_drawn": view.bodies.drawn,
    }
