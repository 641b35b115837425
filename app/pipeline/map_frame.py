"""The shared map frame: where a sensor stands, and its skeletons, rays and events in map terms.

Every sensor sees people in its own camera space (Kinect v2: X to the sensor's left, Y up, Z
along its view). With several sensors and robots, directions only compare in one frame: the
map, ROS's REP-103 ``map`` convention (metres, x east, y north, z up, the floor at z = 0). A
:class:`SensorPose` (position plus yaw, pitch and roll, from ``SensorConfig``) turns camera
points into map points; :func:`map_ray` gives a pointing event's ray in map terms.

The hub fuses sensors in the *level frame*: the map expressed in the camera's axes as the
paper's sensor would see it from the default pose (X east, Y up, Z south, 0.9 m above the map's
origin), so the unchanged recognizer runs on fused bodies and its headings are map headings.

Rotations (intrinsic, applied in this order to a sensor in the paper's pose): yaw clockwise
seen from above, pitch about the sensor's left axis (positive: view tilted down), roll about
its view axis (positive: clockwise seen from behind the sensor).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from app.config import SensorConfig
from app.pipeline.events import Ray

#: Camera axes of the paper's pose in the map: X (left) is east, Y (up) is up, Z (view) south.
CAMERA_TO_MAP_BASE = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
#: Map -> level frame rotation (the camera axes of a sensor in the paper's pose).
MAP_TO_LEVEL = CAMERA_TO_MAP_BASE.T
#: The level frame's origin in the map: where the default sensor stands (the views draw the
#: floor this far below a sensor), so fused bodies stand on the views' floor.
LEVEL_ORIGIN_M = (0.0, 0.0, 0.9)


def _rot_x(deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rot_z(deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True, slots=True)
class SensorPose:
    """A sensor's 6-DoF pose in the map frame; ``rotation`` maps camera vectors to map vectors."""

    sensor_id: str
    position: np.ndarray
    rotation: np.ndarray

    @classmethod
    def from_config(cls, sensor: SensorConfig) -> SensorPose:
        return cls.from_angles(
            sensor.id, sensor.position_m, sensor.yaw_deg, sensor.pitch_deg, sensor.roll_deg
        )

    @classmethod
    def from_angles(
        cls,
        sensor_id: str,
        position_m: Sequence[float],
        yaw_deg: float = 0.0,
        pitch_deg: float = 0.0,
        roll_deg: float = 0.0,
    ) -> SensorPose:
        # Clockwise yaw seen from above is a negative rotation about the map's up axis; pitch
        # down is a positive rotation about the camera's X (left), clockwise roll seen from
        # behind a positive one about its Z (view).
        rotation = _rot_z(-yaw_deg) @ CAMERA_TO_MAP_BASE @ _rot_x(pitch_deg) @ _rot_z(roll_deg)
        return cls(sensor_id, np.asarray(position_m, dtype=np.float64), rotation)

    def to_map(self, points: np.ndarray) -> np.ndarray:
        """Camera-space points ``(..., 3)`` -> map points (NaN stays NaN)."""
        return points @ self.rotation.T + self.position

    def to_level(self, points: np.ndarray) -> np.ndarray:
        """Camera points -> the hub's level frame: what a sensor in the paper's pose at
        :data:`LEVEL_ORIGIN_M` would see if it saw everything."""
        return (self.to_map(points) - np.asarray(LEVEL_ORIGIN_M)) @ MAP_TO_LEVEL.T

    def vector_to_map(self, vector: np.ndarray) -> np.ndarray:
        return self.rotation @ vector

    def from_map(self, points: np.ndarray) -> np.ndarray:
        """Map points -> this sensor's camera space (for simulating what a sensor sees)."""
        return (points - self.position) @ self.rotation

    def as_dict(self) -> dict[str, Any]:
        return {"id": self.sensor_id, "position_m": [float(v) for v in self.position]}


def map_heading_deg(east: float, north: float) -> float:
    """Heading of a map direction, degrees clockwise from north in [0, 360)."""
    angle = math.degrees(math.atan2(east, north)) % 360.0
    return 0.0 if angle >= 360.0 else angle


def floor_hit(
    origin: Sequence[float], direction: Sequence[float], max_range_m: float = 50.0
) -> tuple[float, float, float] | None:
    """Where a map ray meets the floor (z = 0), or None when it does not within range."""
    if direction[2] >= -1e-9 or origin[2] <= 0.0:
        return None
    s = -origin[2] / direction[2]
    if s > max_range_m:
        return None
    x = float(origin[0] + s * direction[0])
    y = float(origin[1] + s * direction[1])
    return round(x, 4), round(y, 4), 0.0


def map_ray(
    pose: SensorPose, origin: Sequence[float], direction: Sequence[float]
) -> dict[str, Any] | None:
    """A camera-space ray (origin point, direction) as map-frame fields; None if degenerate.

    Plain float arithmetic on three-vectors: every emitted event pays this, and a dozen tiny
    numpy calls cost more than the sums themselves.
    """
    ox, oy, oz = float(origin[0]), float(origin[1]), float(origin[2])
    dx, dy, dz = float(direction[0]), float(direction[1]), float(direction[2])
    if not all(map(math.isfinite, (ox, oy, oz, dx, dy, dz))):
        return None
    n = math.sqrt(dx * dx + dy * dy + dz * dz)
    if n < 1e-9:
        return None
    dx, dy, dz = dx / n, dy / n, dz / n
    (r0, r1, r2), (px, py, pz) = pose.rotation.tolist(), pose.position.tolist()
    mo = (
        r0[0] * ox + r0[1] * oy + r0[2] * oz + px,
        r1[0] * ox + r1[1] * oy + r1[2] * oz + py,
        r2[0] * ox + r2[1] * oy + r2[2] * oz + pz,
    )
    md = (
        r0[0] * dx + r0[1] * dy + r0[2] * dz,
        r1[0] * dx + r1[1] * dy + r1[2] * dz,
        r2[0] * dx + r2[1] * dy + r2[2] * dz,
    )
    floor_len = math.hypot(md[0], md[1])
    fields: dict[str, Any] = {
        "map_ray": Ray(
            origin=(round(mo[0], 4), round(mo[1], 4), round(mo[2], 4)),
            direction=(round(md[0], 5), round(md[1], 5), round(md[2], 5)),
        )
    }
    hit = floor_hit(mo, md)
    if hit is not None:
        fields["map_floor_hit"] = hit
    if floor_len > 1e-9:
        fields["map_direction"] = (round(md[0] / floor_len, 5), round(md[1] / floor_len, 5))
        fields["map_heading_deg"] = round(map_heading_deg(md[0], md[1]), 3)
    return fields
