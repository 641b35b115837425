"""Fan-out: 4 sensor publishers x 30 Hz x 6 bodies into one hub over zenoh on loopback.

Each sensor is its own process (:mod:`app.bench.fanout_sensor`) publishing what it sees of the
same six people (a 2 x 3 grid, 1.4 m apart) from its corner of the room (heights 1.0-2.1 m,
pitched 8-20° down, turned toward the middle). The hub is this process: the zenoh source
(association and fusion of 24 views into 6 people), the recognizer and the simulated robot, in
the live runtime's own loop thread. One person points all the time, sweeping the target along
an arc, so ``pointing_updated`` events keep coming; every 6 s the arm drops and rises again.

Figures (measured over ``MEASURE_S`` after a warm-up):

- ``sensor_frames_per_s``: sensor messages the hub took in, per second (the offered load is
  4 x 30 = 120/s), and ``fused_frames_per_s``: frames the recognizer ran on;
- ``event_latency_ms`` p50/p99: from a sensor's send (its wall time in the message) to the
  hub's event on the bus, for events caused by an arriving frame (same clock: loopback);
- ``cpu_ms_per_sensor_frame`` / ``cpu_ms_per_fused_frame``: the hub process's CPU time (every
  thread: zenoh, parsing, fusion, recognizer, robot) over the window, per frame.
"""

from __future__ import annotations

import math
import socket
import subprocess
import sys
import time
from typing import Any

import numpy as np

from app.config import PointbotConfig, SensorConfig
from app.interop.synthetic_site import SitePerson, site_recordings
from app.pipeline.map_frame import SensorPose
from app.pipeline.skeleton import Frame

SITE = "bench"
SENSORS = 4
BODIES = 6
FPS = 30.0
CYCLE_S = 6.0
WARMUP_S = 3.0
MEASURE_S = 12.0


def _sweep(t: float) -> tuple[float, float] | None:
    """The pointing person's target: arm down for the first second of each cycle, a 1.5 s
    steady hold, then sweeping 30°/s along an arc 6 m away."""
    phase = t % CYCLE_S
    if phase < 1.0:
        return None
    angle = 20.0 + max(0.0, phase - 2.5) * 30.0
    r = math.radians(angle)
    return -1.4 + 6.0 * math.sin(r), 0.7 + 6.0 * math.cos(r)


def site() -> tuple[list[SensorConfig], list[SitePerson]]:
    people = [
        SitePerson(f"p{k}", -1.4 + 1.4 * (k % 3), -0.7 + 1.4 * (k // 3), facing_deg=45.0 * k)
        for k in range(BODIES)
    ]
    people[0] = SitePerson("pointer", -1.4, 0.7, facing_deg=30.0, target=_sweep)
    corners = [(-4.0, -4.0, 1.0, 45.0), (4.0, -4.0, 1.5, -45.0), (4.0, 4.0, 2.1, -135.0),
               (-4.0, 4.0, 1.8, 135.0)]  # fmt: skip
    sensors = []
    for k, (x, y, z, heading) in enumerate(corners[:SENSORS]):
        # The paper's pose faces south (heading 180): yaw turns it to face ``heading``.
        sensors.append(
            SensorConfig(
                id=f"s{k + 1}",
                position_m=[x, y, z],
                yaw_deg=(heading % 360.0) - 180.0,
                pitch_deg=8.0 + 4.0 * k,
                roll_deg=0.0,
            )
        )
    return sensors, people


def cycle_frames(index: int) -> list[Frame]:
    """One cycle of what sensor ``index`` sees."""
    sensors, people = site()
    poses = [SensorPose.from_config(s) for s in sensors]
    return site_recordings([poses[index]], people, CYCLE_S, FPS)[sensors[index].id]


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def bench_fanout() -> dict[str, Any]:
    from app.interop.source import ZenohFrameSource
    from app.live.bus import EventRecord
    from app.live.robot_link import SimulationLink
    from app.live.runtime import Runtime

    port = _free_port()
    config = PointbotConfig().patched({"network": {"site": SITE}})
    from app.interop.hub import prepare_config

    config = prepare_config(config)
    source = ZenohFrameSource(f"zenoh://127.0.0.1:{port}/pointbot/{SITE}/*/frames", config)
    runtime = Runtime(config, source, SimulationLink(config), source_name="fanout")
    latencies: list[float] = []
    measuring = [False]

    def on_event(record: EventRecord) -> None:
        origin = source.last_origin_wall_time
        if measuring[0] and origin is not None and str(record.get("type")).startswith("pointing"):
            latencies.append((record["wall_time"] - origin) * 1000.0)

    runtime.bus.subscribe(on_event)
    runtime.start()
    seconds = WARMUP_S + MEASURE_S + 2.0
    senders = [
        subprocess.Popen(
            [sys.executable, "-m", "app.bench.fanout_sensor", str(port), str(k), str(seconds)],
            stdout=subprocess.PIPE,
            text=True,
        )
        for k in range(SENSORS)
    ]
    try:
        for sender in senders:
            assert sender.stdout is not None
            sender.stdout.readline()  # "ready": its frames are rendered
        time.sleep(WARMUP_S)
        detail = source.status().detail["sensors"]
        sensor_frames0 = sum(s["frames"] for s in detail.values())
        fused0 = runtime.stats.frames
        cpu0, wall0 = time.process_time(), time.monotonic()
        measuring[0] = True
        time.sleep(MEASURE_S)
        measuring[0] = False
        cpu, wall = time.process_time() - cpu0, time.monotonic() - wall0
        status = source.status()
        sensor_frames = sum(s["frames"] for s in status.detail["sensors"].values()) - sensor_frames0
        fused = runtime.stats.frames - fused0
        people = len(runtime.snapshot.recognizer.bodies)
        operator = runtime.snapshot.recognizer.operator_id
    finally:
        for sender in senders:
            sender.wait(30)
        runtime.stop()
    lat = np.array(latencies) if latencies else np.array([math.nan])
    return {
        "sensors": SENSORS,
        "rate_hz": FPS,
        "bodies_per_sensor": BODIES,
        "seconds": round(wall, 2),
        "offered_frames_per_s": SENSORS * FPS,
        "sensor_frames_per_s": round(sensor_frames / wall, 1),
        "fused_frames_per_s": round(fused / wall, 1),
        "dropped": status.frames_dropped,
        "errors": status.errors,
        "people_after_fusion": people,
        "operator": operator,
        "events_measured": len(latencies),
        "event_latency_ms": {
            "p50": round(float(np.percentile(lat, 50)), 2),
            "p99": round(float(np.percentile(lat, 99)), 2),
            "max": round(float(lat.max()), 2),
        },
        "cpu_ms_per_sensor_frame": round(cpu * 1000.0 / max(sensor_frames, 1), 3),
        "cpu_ms_per_fused_frame": round(cpu * 1000.0 / max(fused, 1), 3),
        "hub_cpu_share": round(cpu / wall, 3),
    }
