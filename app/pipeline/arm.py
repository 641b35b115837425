"""One arm's measurements in one frame: height, reach, extension, elevation and rays.

Joints arrive as Python lists (one ``[x, y, z]`` per joint, levelled when leveling is on)
because per-joint arithmetic on 3-vectors is several times faster in plain floats than in numpy.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from operator import itemgetter
from typing import Any, Literal

from app.config import DetectionConfig
from app.pipeline.geometry import top_view_direction
from app.pipeline.skeleton import NOT_TRACKED, TRACKED, Joint

Side = Literal["left", "right"]
#: A 3x3 rotation as row lists (levelled space back to sensor space), or None for identity.
Rotation = list[list[float]] | None

ARM: dict[Side, tuple[int, int, int, int]] = {
    "left": (Joint.ShoulderLeft, Joint.ElbowLeft, Joint.WristLeft, Joint.HandLeft),
    "right": (Joint.ShoulderRight, Joint.ElbowRight, Joint.WristRight, Joint.HandRight),
}
HEAD = int(Joint.Head)
#: How many of a body's joints (Kinect v2's order: SpineBase to HandRight) are kept as lists for
#: the scalar checks: every joint the arm readings, the speed hand and the plausibility check look
#: at. Half the skeleton, so half the floats to make for every body in every frame.
ROW_JOINTS = int(Joint.HandRight) + 1


_UNSET: Any = object()


@dataclass(slots=True)
class ArmReading:
    """One arm's measurements in one frame.

    Every arm of every body is read in every frame, but only an arm raised into the band needs
    its floor direction and its 3D ray: those are worked out from the joints on first use.
    """

    side: Side
    present: bool
    """Shoulder, elbow, wrist and hand (and the ray's start) are all delivered (state > 0)."""
    tracked: bool
    """All of them are in state TRACKED, not merely inferred."""
    dy: float = math.nan
    """Hand height minus shoulder height (m)."""
    reach: float = 0.0
    """Top-view shoulder→hand distance (m)."""
    extension: float = 0.0
    """Straight shoulder→hand distance over the arm's length along its bones (1: straight)."""
    elevation_deg: float = math.nan
    """Shoulder→hand angle above the horizontal (deg)."""
    shoulder: Sequence[float] = ()
    hand: Sequence[float] = ()
    start: Sequence[float] = ()
    """The configured ray's start joint (the shoulder by default); all three are [x, y, z]."""
    _arm_direction: tuple[float, float] | None = field(default=_UNSET, init=False, repr=False)
    _direction: tuple[float, float] | None = field(default=_UNSET, init=False, repr=False)

    @property
    def shoulder_y(self) -> float:
        """The shoulder's height (m); NaN when the arm is not seen."""
        return self.shoulder[1] if self.present else math.nan

    @property
    def arm_direction(self) -> tuple[float, float] | None:
        """Top-view unit shoulder→hand vector (used for the symmetry check)."""
        if self._arm_direction is _UNSET:
            self._arm_direction = (
                top_view_direction(self.shoulder, self.hand) if self.present else None
            )
        return self._arm_direction

    @property
    def direction(self) -> tuple[float, float] | None:
        """Top-view unit vector of the configured ray (equation 1)."""
        if self._direction is _UNSET:
            if self.start is self.shoulder:
                self._direction = self.arm_direction
            else:
                self._direction = (
                    top_view_direction(self.start, self.hand) if self.present else None
                )
        return self._direction

    @property
    def ray_origin(self) -> tuple[float, float, float] | None:
        """The configured ray's start (the shoulder by default)."""
        if not self.present:
            return None
        start = self.start
        return (start[0], start[1], start[2])

    @property
    def ray_direction(self) -> tuple[float, float, float] | None:
        """The configured ray's 3D unit vector (start → hand)."""
        if not self.present:
            return None
        start, hand = self.start, self.hand
        rx, ry, rz = hand[0] - start[0], hand[1] - start[1], hand[2] - start[2]
        ray_length = math.sqrt(rx * rx + ry * ry + rz * rz)
        return (rx / ray_length, ry / ray_length, rz / ray_length) if ray_length > 0.0 else None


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
    """Measures one arm; a joint in state NOT_TRACKED counts as missing."""
    return read_arm_with(rows, tracking, side, _PICK[ray_method][side])


def read_arm_with(
    rows: list[list[float]], tracking: list[int], side: Side, pick: Picker
) -> ArmReading:
    """:func:`read_arm` with the arm's picker (see :data:`ARM_PICKERS`) looked up by the caller.

    Called for both arms of every body in every frame: it measures what every frame needs (the
    band, the rise cue's history) and leaves the directions to the reading's first use.
    """
    states = pick(tracking)
    if NOT_TRACKED in states:
        return ArmReading(side, present=False, tracked=False)
    shoulder, elbow, wrist, hand, start = pick(rows)
    xs = shoulder[0] + elbow[0] + wrist[0] + hand[0] + start[0]
    if xs != xs:  # NaN: a joint is missing
        return ArmReading(side, present=False, tracked=False)
    bone_length = math.dist(shoulder, elbow) + math.dist(elbow, wrist) + math.dist(wrist, hand)
    straight = math.dist(shoulder, hand)
    dy = hand[1] - shoulder[1]
    reach = math.hypot(hand[0] - shoulder[0], hand[2] - shoulder[2])
    # Positional: this runs for every arm of every body in every frame, and keyword arguments
    # cost a third of it. The order is ArmReading's fields'.
    return ArmReading(
        side,
        True,  # present
        states == _ALL_TRACKED,  # tracked
        dy,
        reach,
        straight / bone_length if bone_length > 0.0 else 0.0,  # extension
        math.degrees(math.atan2(dy, reach)),  # elevation_deg
        shoulder,
        hand,
        start,
    )


#: Picks (shoulder, elbow, wrist, hand, ray start) of one arm out of a body's joints or
#: tracking states, in one call.
Picker = Callable[[Sequence[Any]], tuple[Any, ...]]
_PICK: dict[str, dict[Side, Picker]] = {
    method: {side: itemgetter(*joints) for side, joints in arms.items()}
    for method, arms in _ARM_JOINTS.items()
}
#: Per ray method, the (left, right) pickers, for a caller that reads both arms of every body.
ARM_PICKERS: dict[str, tuple[Picker, Picker]] = {
    method: (picks["left"], picks["right"]) for method, picks in _PICK.items()
}
_ALL_TRACKED = (TRACKED,) * 5


def pointing_shape(reading: ArmReading, det: DetectionConfig) -> bool:
    """Whether the arm itself has a pointing shape: a floor direction and, when the robust
    checks ask for it, stretched out and reaching away from the body."""
    if reading.direction is None:
        return False
    return not det.require_extension or (
        reading.extension >= det.min_extension and reading.reach >= det.min_reach_m
    )


#: ``(by_height, low, high)``, see :func:`band`.
Band = tuple[bool, float, float]


def band(det: DetectionConfig, margin: float = 0.0) -> Band:
    """``(by_height, low, high)``: the band an arm is raised into to point.

    An arm is in it when ``low <= (abs(dy) if by_height else elevation_deg) <= high``: by
    height (the paper's criterion) in metres, else by elevation in degrees. An arm not seen is in
    none (its height and elevation are NaN). ``margin`` widens the band by that share of the
    release hysteresis: 0 to start a gesture, 1 to keep one going.
    """
    if det.criterion == "height":
        return True, -math.inf, det.tolerance_m + margin * det.release_hysteresis_m
    widen = margin * det.release_hysteresis_deg
    return False, det.lowest_elevation_deg - widen, det.max_elevation_deg + widen


def bands(det: DetectionConfig) -> tuple[Band, Band]:
    """The band that starts a gesture and the wider one that keeps it going."""
    return band(det), band(det, margin=1.0)


def rotate(rotation: Rotation, v: tuple[float, float, float]) -> tuple[float, float, float]:
    if rotation is None:
        return v
    r0, r1, r2 = rotation
    return (
        r0[0] * v[0] + r0[1] * v[1] + r0[2] * v[2],
        r1[0] * v[0] + r1[1] * v[1] + r1[2] * v[2],
        r2[0] * v[0] + r2[1] * v[1] + r2[2] * v[2],
    )
