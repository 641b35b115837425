"""One-armed everyday actions that end in an extended, still arm: the poses that fool pointing.

On real everyday recordings, the false pointing alarms were one-armed pushes, throws and moments
between actions: an arm extended 0.5–0.7 m toward the sensor, still (0.01–0.14 m/s), held for a
second or more. These motions reproduce them, each as keyframes of the hand's offset from its
shoulder in body-local metres (right, up, forward), joined by straight hand paths with
minimum-jerk timing: people move the hand along a nearly straight line between two points
(Morasso 1981; Flash & Hogan 1985), so the elbow bends on the way and the arm unfolds, which is
exactly what tells these apart from pointing (an arm swung up straight about the shoulder).

- ``push_one_arm``: hand to the chest, pushed forward at shoulder height, held, back;
- ``pull``: reach forward, grab, pull back to the chest and hold there;
- ``throw``: wind up behind the head, throw forward and down, follow-through held;
- ``reach_take``: reach out at chest height to take something, hold while grasping, bring it in;
- ``show``: bring an object up to the chest, hold it out at shoulder height to show it.

Each cycle repeats until the action's duration is used up.
"""

from __future__ import annotations

from typing import Literal, get_args

import numpy as np

from app.device.synthetic.body_model import BodyShape, Placement, Side, rest_hand_offset

OneArmKind = Literal["push_one_arm", "pull", "throw", "reach_take", "show"]
ONE_ARM_KINDS: tuple[OneArmKind, ...] = get_args(OneArmKind)

#: A keyframe: (seconds to get there from the previous one, hand offset or "rest").
Key = tuple[float, tuple[float, float, float] | None]


def _keys(kind: OneArmKind, shape: BodyShape) -> list[Key]:
    """The cycle's keyframes; offsets in (inward, up, forward) metres, reach-scaled forward."""
    reach = shape.arm_reach_m
    half = shape.shoulder_width_m / 2
    chest = (half - 0.06, -0.14, 0.16)
    if kind == "push_one_arm":
        out = (0.02, -0.02, 0.96 * reach)
        return [(0.6, chest), (0.5, out), (1.8, out), (0.5, chest), (0.6, None), (0.8, None)]
    if kind == "pull":
        out = (0.02, -0.08, 0.95 * reach)
        return [(0.8, out), (0.6, out), (0.6, chest), (1.2, chest), (0.6, None), (0.8, None)]
    if kind == "throw":
        wind = (-0.05, 0.25, -0.20)
        follow = (0.03, -0.10, 0.95 * reach)
        return [(0.7, wind), (0.3, wind), (0.25, follow), (1.4, follow), (0.7, None), (0.8, None)]
    if kind == "reach_take":
        out = (0.04, -0.16, 0.93 * reach)
        return [(0.8, out), (1.3, out), (0.6, chest), (0.5, chest), (0.6, None), (0.8, None)]
    # show
    out = (0.03, -0.03, 0.94 * reach)
    return [(0.7, chest), (0.4, chest), (0.6, out), (2.0, out), (0.7, None), (0.8, None)]


def _smooth(s: float) -> float:
    s = min(1.0, max(0.0, s))
    return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))


def one_arm_offset(
    kind: OneArmKind, t: float, shape: BodyShape, placement: Placement, side: Side
) -> np.ndarray:
    """The acting hand's offset from its shoulder (camera space) at ``t`` into the action."""
    keys = _keys(kind, shape)
    period = sum(d for d, _ in keys)
    t = t % period
    rest = rest_hand_offset(shape, placement, side)
    sign = 1.0 if side == "right" else -1.0

    def offset(point: tuple[float, float, float] | None) -> np.ndarray:
        if point is None:
            return rest
        inward, up, forward = point
        # "inward" is toward the body's midline: the right hand moves to the person's left.
        return placement.direction(-sign * inward, up, forward)

    previous = rest
    for duration, point in keys:
        target = offset(point)
        if t <= duration:
            s = _smooth(t / duration) if duration > 0 else 1.0
            return previous + s * (target - previous)
        t -= duration
        previous = target
    return previous


def cycle_s(kind: OneArmKind, shape: BodyShape) -> float:
    """Length (s) of one cycle of the action."""
    return sum(d for d, _ in _keys(kind, shape))
