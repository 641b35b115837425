"""Motions: what a synthetic person's arms do over time, with natural (minimum-jerk) timing.

A motion is a pure function of time since its start, returning a :class:`~.body_model.Pose`; it
knows the person's shape and placement because a hand's reach and "forward" depend on them.
Pure functions keep every rendering reproducible and let ground truth (when a hand enters the
shoulder band) be computed from the motion itself rather than from sampled frames.

Human point-to-point arm movements follow the minimum-jerk profile (Flash & Hogan 1985), so raises
and lowerings here use it. Besides pointing, the everyday actions the recognizer must *not* take
for pointing are here too: each one brings a hand near shoulder height.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, Protocol, get_args

import numpy as np

from app.device.synthetic.arm_actions import ONE_ARM_KINDS, OneArmKind, cycle_s, one_arm_offset
from app.device.synthetic.body_model import (
    BodyShape,
    Placement,
    Pose,
    Side,
    heading_vector,
    rest_hand_offset,
    side_sign,
)


def minimum_jerk(s: float) -> float:
    """The minimum-jerk position profile 10s³ − 15s⁴ + 6s⁵ on s clamped to [0, 1]."""
    s = min(1.0, max(0.0, s))
    return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))


def slerp_offset(a: np.ndarray, b: np.ndarray, s: float) -> np.ndarray:
    """Interpolates two hand offsets: direction along the great circle, length linearly.

    Swinging the direction (rather than moving the hand in a straight line) is what a shoulder
    joint does, and keeps the hand at arm's length while the arm rises.
    """
    la, lb = float(np.linalg.norm(a)), float(np.linalg.norm(b))
    ua, ub = a / la, b / lb
    cos_w = float(np.clip(np.dot(ua, ub), -1.0, 1.0))
    w = math.acos(cos_w)
    if w < 1e-6:
        direction = ua
    else:
        direction = (math.sin((1 - s) * w) * ua + math.sin(s * w) * ub) / math.sin(w)
    return direction * ((1 - s) * la + s * lb)


class Motion(Protocol):
    """Anything that poses a body over ``[0, duration_s]`` seconds."""

    @property
    def duration_s(self) -> float: ...

    def pose(self, t: float, shape: BodyShape, placement: Placement) -> Pose: ...


@dataclass(frozen=True, slots=True)
class Idle:
    """Standing with the arms hanging (the person's sway is added by the renderer)."""

    duration_s: float = 1.0

    def pose(self, t: float, shape: BodyShape, placement: Placement) -> Pose:
        return Pose()


@dataclass(frozen=True, slots=True)
class Sway:
    """Slow postural sway of the upper body: a few incommensurate sinusoids per axis, seeded.

    It is a function of absolute time so that consecutive motions join without jumps.
    """

    amplitude_m: float = 0.008
    seed: int = 0
    _phases: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        rng = np.random.default_rng(self.seed)
        object.__setattr__(self, "_phases", rng.uniform(0, 2 * math.pi, (3, 3)))

    def shift(self, t: float) -> np.ndarray:
        freqs = np.array([0.13, 0.29, 0.47])
        waves = np.sin(2 * math.pi * freqs * t + self._phases).sum(axis=1) / 3.0
        return self.amplitude_m * waves * np.array([1.0, 0.25, 1.0])


def pointing_offset(shape: BodyShape, heading_deg: float, elevation_deg: float = 0.0) -> np.ndarray:
    """A straight arm's hand offset from the shoulder, pointing at a map heading.

    The top-view direction is exactly ``(sin h, −cos h)``; ``elevation_deg`` tilts the arm up
    (positive) or down without changing it.
    """
    e = math.radians(elevation_deg)
    direction = heading_vector(heading_deg) * math.cos(e) + np.array([0.0, math.sin(e), 0.0])
    return direction * shape.arm_reach_m


def speed_hand_offset(
    shape: BodyShape, placement: Placement, side: Side, height_rel_head_m: float
) -> tuple[np.ndarray, float]:
    """The speed hand's offset from its shoulder for a hand-minus-head height H (equation 2).

    The hand is held in front of the body and a little out, close enough that its top-view reach
    stays well below a pointing arm's. Heights out of the arm's reach are clamped; the second
    value is the H actually achieved, which callers should use as ground truth.
    """
    reach = shape.arm_reach_m
    dy = height_rel_head_m + shape.head_above_shoulder_m
    dy = float(np.clip(dy, -0.97 * reach, 0.97 * reach))
    horizontal = min(0.30, 0.9 * math.sqrt(reach * reach - dy * dy))
    direction = placement.direction(0.5 * side_sign(side), 0.0, 0.85)
    direction = direction / np.linalg.norm(direction)
    offset = direction * horizontal + np.array([0.0, dy, 0.0])
    return offset, dy - shape.head_above_shoulder_m


def other_side(side: Side) -> Side:
    return "left" if side == "right" else "right"


@dataclass(frozen=True, slots=True)
class PointingMotion:
    """Raise an arm to point at a map heading, hold it, lower it; optionally show a speed.

    The other ("speed") hand rises half a raise later than the pointing hand, so the pointing arm
    is unambiguously the one lifted first (the paper's arm rule), and is in place well before the
    recognizer's hold time has passed. ``heading_deg`` is where the arm actually points: apply any
    aim error before constructing the motion.
    """

    heading_deg: float
    arm: Side = "right"
    #: Speed hand height relative to the head (m, equation 2's H); None leaves it hanging.
    speed_hand_height_m: float | None = None
    elevation_deg: float = 0.0
    raise_s: float = 0.9
    hold_s: float = 1.8
    lower_s: float = 0.8

    @property
    def duration_s(self) -> float:
        return self.raise_s + self.hold_s + self.lower_s

    @property
    def speed_arm(self) -> Side:
        return other_side(self.arm)

    def _progress(self, t: float, start: float, rise: float, lower_at: float) -> float:
        if t < lower_at:
            return minimum_jerk((t - start) / rise) if rise > 0 else float(t >= start)
        return 1.0 - minimum_jerk((t - lower_at) / self.lower_s) if self.lower_s > 0 else 0.0

    def pose(self, t: float, shape: BodyShape, placement: Placement) -> Pose:
        lower_at = self.raise_s + self.hold_s
        rest = rest_hand_offset(shape, placement, self.arm)
        target = pointing_offset(shape, self.heading_deg, self.elevation_deg)
        s = self._progress(t, 0.0, self.raise_s, lower_at)
        hands: dict[Side, np.ndarray | None] = {
            self.arm: slerp_offset(rest, target, s),
            self.speed_arm: None,
        }
        if self.speed_hand_height_m is not None:
            other = self.speed_arm
            speed_target, _ = speed_hand_offset(shape, placement, other, self.speed_hand_height_m)
            s2 = self._progress(t, 0.5 * self.raise_s, self.raise_s, lower_at)
            hands[other] = slerp_offset(rest_hand_offset(shape, placement, other), speed_target, s2)
        return Pose(left_hand=hands["left"], right_hand=hands["right"])


ActionKind = Literal[
    "clapping",
    "reading",
    "carrying",
    "pushing",
    "waving",
    "boxing",
    "brushing_teeth",
    OneArmKind,
]
ACTION_KINDS: tuple[ActionKind, ...] = get_args(ActionKind)


@dataclass(frozen=True, slots=True)
class EverydayAction:
    """An everyday movement that brings a hand near shoulder height without pointing.

    These are the negative cases of the recognizer: the paper's criterion alone (a hand within
    13 cm of the shoulder's height for 1 s) fires on most of them; pointbot's robust preset must
    not. Each blends in from the resting arms and back out with minimum-jerk ramps.
    """

    kind: ActionKind
    duration_s: float = 6.0
    #: The arm of one-armed actions (waving, brushing teeth).
    arm: Side = "right"
    ramp_s: float = 0.7

    def _local_hands(
        self, t: float, shape: BodyShape
    ) -> tuple[np.ndarray | None, np.ndarray | None]:
        """Hand offsets from each shoulder in body-local (right, up, forward) metres.

        ``None`` leaves that arm hanging.
        """
        half = shape.shoulder_width_m / 2
        reach = shape.arm_reach_m
        tau = 2 * math.pi * t

        def both(inward: float, up: float, forward: float) -> tuple[np.ndarray, np.ndarray]:
            # inward: distance of each hand from the body's midline.
            return (
                np.array([half - inward, up, forward]),
                np.array([-(half - inward), up, forward]),
            )

        if self.kind == "clapping":
            gap = 0.02 + 0.11 * (0.5 + 0.5 * math.cos(tau * 2.0))
            return both(gap, -0.12, 0.30)
        if self.kind == "reading":
            return both(0.12, -0.09 + 0.01 * math.sin(tau * 0.3), 0.30)
        if self.kind == "carrying":
            return both(0.20, -0.06 + 0.015 * math.sin(tau * 1.8), 0.32)
        if self.kind == "pushing":
            forward = 0.25 + 0.22 * (0.5 - 0.5 * math.cos(tau * 0.5))
            return both(half - 0.02, -0.03, forward)
        if self.kind == "boxing":
            phase = tau * 0.75
            out_l = max(0.0, math.sin(phase)) ** 2
            out_r = max(0.0, -math.sin(phase)) ** 2
            left = np.array([half - 0.08, 0.0, 0.16 + 0.30 * out_l])
            right = np.array([-(half - 0.08), 0.0, 0.16 + 0.30 * out_r])
            return left, right
        one: np.ndarray
        if self.kind == "waving":
            angle = math.radians(45.0 + 35.0 * math.sin(tau * 1.0))
            one = np.array([math.sin(angle), 0.0, math.cos(angle)]) * 0.95 * reach
        else:  # brushing_teeth: the fist below the mouth (the brush reaches up), scrubbing.
            one = np.array(
                [
                    -(half - 0.02) + 0.02 * math.sin(tau * 3.0),
                    0.45 * shape.head_above_shoulder_m,
                    0.12,
                ]
            )
        if self.arm == "left":
            one = one * np.array([-1.0, 1.0, 1.0])
            return one, None
        return None, one

    def pose(self, t: float, shape: BodyShape, placement: Placement) -> Pose:
        if self.kind in ONE_ARM_KINDS:
            return self._one_arm_pose(t, shape, placement)
        blend = minimum_jerk(t / self.ramp_s) * (
            1.0 - minimum_jerk((t - (self.duration_s - self.ramp_s)) / self.ramp_s)
        )
        local = self._local_hands(t, shape)
        out: list[np.ndarray | None] = []
        for side, hand in zip(("left", "right"), local, strict=True):
            if hand is None:
                out.append(None)
                continue
            target = placement.direction(float(hand[0]), float(hand[1]), float(hand[2]))
            rest = rest_hand_offset(shape, placement, side)  # type: ignore[arg-type]
            out.append(rest + blend * (target - rest))
        return Pose(left_hand=out[0], right_hand=out[1])

    def _one_arm_pose(self, t: float, shape: BodyShape, placement: Placement) -> Pose:
        """Whole cycles of a one-armed action (:mod:`.arm_actions`); the other arm hangs."""
        kind = self.kind
        assert kind in ONE_ARM_KINDS
        period = cycle_s(kind, shape)  # type: ignore[arg-type]
        cycles = max(1, int(self.duration_s // period))
        if t < 0.0 or t >= cycles * period:
            return Pose()
        hand = one_arm_offset(kind, t, shape, placement, self.arm)  # type: ignore[arg-type]
        if self.arm == "left":
            return Pose(left_hand=hand)
        return Pose(right_hand=hand)


@dataclass(frozen=True, slots=True)
class Walk:
    """Walking in a straight line from one floor point to another (entering or leaving view).

    The legs are not animated (the recognizer ignores them); the arms swing and the body bobs.
    """

    start: tuple[float, float]
    end: tuple[float, float]
    speed_m_s: float = 1.2

    @property
    def duration_s(self) -> float:
        return float(np.hypot(self.end[0] - self.start[0], self.end[1] - self.start[1])) / max(
            self.speed_m_s, 1e-6
        )

    def placement_at(self, t: float, base: Placement) -> Placement:
        s = min(1.0, max(0.0, t / self.duration_s)) if self.duration_s > 0 else 1.0
        x = self.start[0] + s * (self.end[0] - self.start[0])
        z = self.start[1] + s * (self.end[1] - self.start[1])
        dx, dz = self.end[0] - self.start[0], self.end[1] - self.start[1]
        facing = math.degrees(math.atan2(dx, -dz)) if (dx or dz) else base.facing_deg
        return Placement(x_m=x, z_m=z, facing_deg=facing, floor_y_m=base.floor_y_m)

    def pose(self, t: float, shape: BodyShape, placement: Placement) -> Pose:
        swing = 0.35 * math.sin(2 * math.pi * 0.9 * t)
        hands = []
        for side in ("left", "right"):
            s = side_sign(side)  # type: ignore[arg-type]
            d = placement.direction(0.06 * s, -1.0, swing * s)
            hands.append(d / np.linalg.norm(d) * 0.95 * shape.arm_reach_m)
        bob = np.array([0.0, 0.015 * abs(math.sin(2 * math.pi * 0.9 * t)), 0.0])
        return Pose(left_hand=hands[0], right_hand=hands[1], torso_shift=bob)
