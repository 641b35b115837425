"""The key expressions pointbot publishes under, and the JSON envelopes of its messages.

Everything lives under ``pointbot/<site>/``::

    pointbot/<site>/<sensor>/frames              one frame: {"sensor", "seq", "wall_time", "frame"}
    pointbot/<site>/<sensor>/events/<type>       one event, as on the REST/WebSocket API
    pointbot/<site>/<sensor>/operator            {"t", "operator_id", "gesture", ...}
    pointbot/<site>/<sensor>/pointing/target     geometry_msgs/msg/PoseStamped (CDR)
    pointbot/<site>/<sensor>/pointing/ray        visualization_msgs/msg/Marker (CDR)
    pointbot/<site>/robots/<robot>/state         the robot's state
    pointbot/<site>/robots/<robot>/cmd           {"heading_deg", "speed", "stop", ...}

A hub publishes under its own ``sensor.id`` (``hub`` by default). docs/interop.md shows every
message.
"""

from __future__ import annotations

import time
from typing import Any

from app.config import SensorConfig

ROOT = "pointbot"


def sensor_key(site: str, sensor: str, leaf: str) -> str:
    return f"{ROOT}/{site}/{sensor}/{leaf}"


def frames_key(site: str, sensor: str = "*") -> str:
    return sensor_key(site, sensor, "frames")


def event_key(site: str, sensor: str, event_type: str) -> str:
    return sensor_key(site, sensor, f"events/{event_type}")


def robot_key(site: str, robot: str, leaf: str) -> str:
    return f"{ROOT}/{site}/robots/{robot}/{leaf}"


def sensor_block(sensor: SensorConfig) -> dict[str, Any]:
    """The sensor's identity and pose, sent with every frame so a hub needs no extra setup."""
    return {
        "id": sensor.id,
        "position_m": list(sensor.position_m),
        "yaw_deg": sensor.yaw_deg,
        "pitch_deg": sensor.pitch_deg,
        "roll_deg": sensor.roll_deg,
    }


def frame_envelope(sensor: SensorConfig, seq: int, frame_obj: dict[str, Any]) -> dict[str, Any]:
    return {
        "sensor": sensor_block(sensor),
        "seq": seq,
        "wall_time": time.time(),
        "frame": frame_obj,
    }


def sensor_from_block(block: Any, where: str) -> SensorConfig:
    """Validates a frame envelope's ``sensor`` block; raises ValueError naming ``where``."""
    if not isinstance(block, dict):
        raise ValueError(f"{where}: 'sensor' must be an object with id and position_m")
    try:
        return SensorConfig.model_validate(block)
    except ValueError as error:
        raise ValueError(f"{where}: sensor: {error}") from None
