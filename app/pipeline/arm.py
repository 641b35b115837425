"""One arm's measurements in one frame: height, reach, extension, elevation and rays.

Joints arrive as Python lists (one ``[x, y, z]`` per joint, levelled when leveling is on)
because per-joint arithmetic on 3-vectors is several times faster in plain floats than in numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from app.config import DetectionConfig
from app.pipeline.geometry import MIN_TOP_VIEW_LENGTH_M, top_view_direction
from app.pipeline.skeleton import NOT_TRACKED, TRACKED, Joint

Side = Literal["left", "right"]
#: A 3x3 rotation as row lists (levelled space back to sensor space), or None for identity.
Rotation = list[list[float]] | None

ARM: dict[Side, tuple[int, int, int, int]] = {
    "left": (Joint.ShoulderLeft, Joint.ElbowLeft, Joint.WristLeft, Joint.HandLeft),
    "right": (Joint.ShoulderRight, Joint.ElbowRight, Joint.WristRight, Joint.HandRight),
}
HEAD = int(Joint.Head)


@dataclass(slots=True)
class ArmReading:
    """One arm's measurements in one frame."""

    side: Side
    present: bool
    """Shoulder, elbow, wrist and hand (and the ray's start) are all delivered (state > 0)."""
    tracked: bool
    """All of them are in state TRACKED, not merely inferred."""
    shoulder_y: float = math.nan
    dy: float = math.nan
    """Hand height minus shoulder height (m)."""
    reach: float = 0.0
    """Top-view shoulder→hand distance (m)."""
    length: float = 0.0
    """Straight shoulder→hand distance (m)."""
    extension: float = 0.0
    """Straight shoulder→hand distance over the arm's length along its bones (1: straight)."""
    elevation_deg: float = math.nan
    """Shoulder→hand angle above the horizontal (deg)."""
    arm_direction: tuple[float, float] | None = None
    """Top-view unit shoulder→hand vector (used for the symmetry check)."""
    direction: tuple[float, float] | None = None
    """Top-view unit vector of the configured ray (equation 1)."""
    ray_origin: tuple[float, float, float] | None = None
    """The configured ray's start (the shoulder by default)."""
    ray_direction: tuple[float, float, float] | None = None
    """The configured ray's 3D unit vector (start → hand)."""


#: Per ray method and arm: (shoulder, elbow, wrist, hand, ray start) joint indices.
_ARM_JOINTS: dict[str, dict[Side, tuple[int, int, int, int, int]]] = {
    method: {side: (*ARM[side], start(side)) for side in ("left", "right")}
    for method, start in (
        ("shoulder-hand", lambda side: ARM[side][0]),
        ("head-hand", lambda side: HEAD),
        ("elbow-hand", lambda side: ARM[side][1]),
    )
}


def read_arm(
    rows: list[list[float]], tracking: list[int], side: Side, ray_method: str
) -> ArmReading:
    """Measures one arm; a joint in state NOT_TRACKED counts as missing.

    Called for both arms of every body in every frame, so it reads the joints once and
    reuses what two measurements share (the shoulder→hand top-view length is the reach).
    """
    shoulder_i, elbow_i, wrist_i, hand_i, start_i = _ARM_JOINTS[ray_method][side]
    states = (
        tracking[shoulder_i],
        tracking[elbow_i],
        tracking[wrist_i],
        tracking[hand_i],
        tracking[start_i],
    )
    if NOT_TRACKED in states:
        return ArmReading(side, present=False, tracked=False)
    shoulder, elbow, wrist, hand = rows[shoulder_i], rows[elbow_i], rows[wrist_i], rows[hand_i]
    start = rows[start_i]
    if math.isnan(shoulder[0] + elbow[0] + wrist[0] + hand[0] + start[0]):
        return ArmReading(side, present=False, tracked=False)
    bone_length = math.dist(shoulder, elbow) + math.dist(elbow, wrist) + math.dist(wrist, hand)
    straight = math.dist(shoulder, hand)
    dx, dy, dz = hand[0] - shoulder[0], hand[1] - shoulder[1], hand[2] - shoulder[2]
    reach = math.hypot(dx, dz)
    # top_view_direction(shoulder, hand), from the reach already measured.
    arm_direction = (dx / reach, dz / reach) if reach > MIN_TOP_VIEW_LENGTH_M else None
    if start_i == shoulder_i:
        rx, ry, rz = dx, dy, dz
        direction = arm_direction
    else:
        rx, ry, rz = hand[0] - start[0], hand[1] - start[1], hand[2] - start[2]
        direction = top_view_direction(start, hand)
    ray_length = math.sqrt(rx * rx + ry * ry + rz * rz)
    return ArmReading(
        side=side,
        present=True,
        tracked=states == _ALL_TRACKED,
        shoulder_y=shoulder[1],
        dy=dy,
        reach=reach,
        length=straight,
        extension=straight / bone_length if bone_length > 0.0 else 0.0,
        elevation_deg=math.degrees(math.atan2(dy, reach)),
        arm_direction=arm_direction,
        direction=direction,
        ray_origin=(start[0], start[1], start[2]),
        ray_direction=(
            (rx / ray_length, ry / ray_length, rz / ray_length) if ray_length > 0.0 else None
        ),
    )


_ALL_TRACKED = (TRACKED,) * 5


def pointing_shape(reading: ArmReading, det: DetectionConfig) -> bool:
    """Whether the arm itself has a pointing shape: a floor direction and, when the robust
    checks ask for it, stretched out and reaching away from the body."""
    if reading.direction is None:
        return False
    return not det.require_extension or (
        reading.extension >= det.min_extension and reading.reach >= det.min_reach_m
    )


def in_band(reading: ArmReading, det: DetectionConfig, margin: float = 0.0) -> bool:
    """Whether the arm is raised to point: the paper's height band or the elevation band.

    ``margin`` widens the band (in metres or degrees, per the criterion) by that share of the
    release hysteresis: 0 to start a gesture, 1 to keep one going.
    """
    if not reading.present:
        return False
    if det.criterion == "height":
        return abs(reading.dy) <= det.tolerance_m + margin * det.release_hysteresis_m
    widen = margin * det.release_hysteresis_deg
    return (
        det.lowest_elevation_deg - widen <= reading.elevation_deg <= det.max_elevation_deg + widen
    )


def rotate(rotation: Rotation, v: tuple[float, float, float]) -> tuple[float, float, float]:
    if rotation is None:
        return v
    r0, r1, r2 = rotation
    return (
        r0[0] * v[0] + r0[1] * v[1] + r0[2] * v[2],
        r1[0] * v[0] + r1[1] * v[1] + r1[2] * v[2],
        r2[0] * v[0] + r2[1] * v[1] + r2[2] * v[2],
    )
