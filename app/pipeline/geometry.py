"""The paper's geometry: top-view direction (equation 1), map heading, compass, speed (equation 2).

Camera space is Kinect v2's (X to the sensor's left, Y up, Z along its view). The top view drops
Y. With the paper's pose (sensor facing south, person facing it), north is −Z and east is +X; a
sensor rotated by ``yaw_deg`` clockwise on the map rotates every heading by the same angle.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from app.config import SpeedConfig

COMPASS_LABELS: tuple[str, ...] = ("N", "NE", "E", "SE", "S", "SW", "W", "NW")
#: Below this top-view length (m) a shoulder→hand line has no meaningful direction.
MIN_TOP_VIEW_LENGTH_M = 1e-6


def top_view_direction(start: Sequence[float], end: Sequence[float]) -> tuple[float, float] | None:
    """Equation 1: the unit (P_x, P_z) from ``start`` to ``end`` in the X–Z plane.

    ``None`` when the two points are (nearly) above each other, since then the line has no
    direction on the floor.
    """
    dx = end[0] - start[0]
    dz = end[2] - start[2]
    length = math.hypot(dx, dz)
    if not length > MIN_TOP_VIEW_LENGTH_M:
        return None
    return dx / length, dz / length


def heading_deg(direction: tuple[float, float], yaw_deg: float = 0.0) -> float:
    """Map heading of a top-view camera direction, degrees clockwise from north in [0, 360).

    The sensor's view axis (+Z) points at heading 180 + yaw (south in the paper's pose) and its
    +X axis 90° counter-clockwise of that, hence ``180 + yaw + atan2(-x, z)``.
    """
    angle = 180.0 + yaw_deg + math.degrees(math.atan2(-direction[0], direction[1]))
    angle %= 360.0
    return 0.0 if angle >= 360.0 else angle


def compass_label(heading: float) -> str:
    """The 8-way compass sector (each 45° wide, centred on its direction) a heading lies in."""
    return COMPASS_LABELS[int(((heading % 360.0) + 22.5) // 45.0) % 8]


def heading_to_map_vector(heading: float) -> tuple[float, float]:
    """Unit (east, north) vector on the map for a heading; the robot simulator's frame."""
    radians = math.radians(heading)
    return math.sin(radians), math.cos(radians)


def angle_between_deg(a: tuple[float, float], b: tuple[float, float]) -> float:
    """Unsigned angle (deg) between two unit 2D vectors."""
    dot = max(-1.0, min(1.0, a[0] * b[0] + a[1] * b[1]))
    return math.degrees(math.acos(dot))


def spread_from_mean_deg(sum_x: float, sum_z: float, direction: tuple[float, float]) -> float:
    """Angle (deg) between ``direction`` and the mean of the directions summed in ``sum_x, sum_z``
    (180 when they cancel out): how far a held arm has wandered from where it pointed so far."""
    norm = math.hypot(sum_x, sum_z)
    if norm == 0.0:
        return 180.0
    return angle_between_deg((sum_x / norm, sum_z / norm), direction)


def heading_difference_deg(a: float, b: float) -> float:
    """Unsigned smallest difference between two headings, in [0, 180]."""
    return abs((a - b + 180.0) % 360.0 - 180.0)


def speed_from_height(hand_minus_head_m: float, config: SpeedConfig) -> float:
    """Equation 2 with the signed hand-to-head difference, clamped to the configured range.

    With the defaults (range −0.6..0.6 m, 1..4 px/s) this is the paper's
    ``D = (V_max − V_min) / 1.2 · (H + 0.6) + V_min``; a hand at head height gives 2.5.
    """
    h_min, h_max, v_min = config.h_min_m, config.h_max_m, config.v_min
    h = min(max(hand_minus_head_m, h_min), h_max)
    return (config.v_max - v_min) / (h_max - h_min) * (h - h_min) + v_min
