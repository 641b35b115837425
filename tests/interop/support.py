"""Shared pieces of the zenoh tests: free ports, a listening test session, a synthetic site."""

from __future__ import annotations

import json
import socket
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from app.config import PointbotConfig
from app.device.recorder import FrameRecorder
from app.interop.endpoints import ZenohEndpoint, session_config
from app.interop.synthetic_site import SitePerson, aim_after, site_recordings
from app.pipeline.map_frame import SensorPose

SITE = "lab"
#: Two sensors looking at the same person from different 6-DoF poses.
SENSORS: dict[str, dict[str, Any]] = {
    "a": {"id": "a", "position_m": [0.0, 0.0, 0.9], "yaw_deg": 20.0},
    "b": {
        "id": "b",
        "position_m": [4.0, 0.5, 1.6],
        "yaw_deg": -40.0,
        "pitch_deg": 15.0,
        "roll_deg": 5.0,
    },
}
STAND = (2.0, -2.5)
TARGET = (8.0, 0.5)


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def sensor_config(name: str) -> PointbotConfig:
    return PointbotConfig().patched({"sensor": SENSORS[name], "network": {"site": SITE}})


def write_site(directory: Path, seconds: float = 40.0, start_s: float = 0.5) -> dict[str, Path]:
    """One recording per sensor of the person pointing at TARGET from ``start_s`` on, plus a
    config per sensor (its pose; its own simulated robot id, so only the hub drives ``robot``)."""
    poses = [SensorPose.from_config(sensor_config(name).sensor) for name in SENSORS]
    person = SitePerson("operator", *STAND, facing_deg=60.0, target=aim_after(start_s, TARGET))
    paths: dict[str, Path] = {}
    for sensor_id, frames in site_recordings(poses, [person], seconds).items():
        path = directory / f"{sensor_id}.jsonl"
        with FrameRecorder(path, fsync_interval_s=None) as recorder:
            for frame in frames:
                recorder.write(frame)
        paths[sensor_id] = path
        config = directory / f"{sensor_id}.json"
        network = {"site": SITE, "robot_id": f"sim-{sensor_id}"}
        config.write_text(json.dumps({"sensor": SENSORS[sensor_id], "network": network}))
        paths[f"{sensor_id}-config"] = config
    return paths


class Collector:
    """A zenoh session of the test's own, recording every sample under a key expression."""

    def __init__(self, port: int, key: str, mode: str = "connect") -> None:
        import zenoh

        endpoint = ZenohEndpoint("127.0.0.1", port, key, mode)  # type: ignore[arg-type]
        self.session = zenoh.open(session_config(endpoint))
        self.samples: list[tuple[float, str, bytes]] = []
        self._lock = threading.Lock()
        self._subscriber = self.session.declare_subscriber(key, self._on_sample)

    def _on_sample(self, sample: Any) -> None:
        with self._lock:
            self.samples.append((time.monotonic(), str(sample.key_expr), sample.payload.to_bytes()))

    def json(self, key_suffix: str) -> list[tuple[float, dict[str, Any]]]:
        with self._lock:
            items = list(self.samples)
        return [(t, json.loads(p)) for t, k, p in items if k.endswith(key_suffix)]

    def raw(self, key_suffix: str) -> list[bytes]:
        with self._lock:
            return [p for _, k, p in self.samples if k.endswith(key_suffix)]

    def wait(self, predicate: Callable[[], Any], timeout: float, what: str) -> Any:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            result = predicate()
            if result:
                return result
            time.sleep(0.05)
        keys = sorted({k for _, k, _ in self.samples})
        raise AssertionError(f"timed out after {timeout} s waiting for {what}; keys seen: {keys}")

    def close(self) -> None:
        self._subscriber.undeclare()
        self.session.close()


def true_heading() -> float:
    import math

    return math.degrees(math.atan2(TARGET[0] - STAND[0], TARGET[1] - STAND[1])) % 360.0
