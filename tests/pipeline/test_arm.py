"""One arm's reading, field by field, against the geometry worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.config import PointbotConfig
from app.pipeline.arm import ROW_JOINTS, read_arm
from app.pipeline.plausibility import implausibility
from app.pipeline.skeleton import INFERRED, NOT_TRACKED, TRACKED, Joint

SHOULDER = (0.20, 1.40, 2.50)
ELBOW = (0.45, 1.45, 2.40)
WRIST = (0.70, 1.50, 2.30)
HAND = (0.78, 1.52, 2.27)
HEAD = (0.0, 1.65, 2.5)


def _rows() -> list[list[float]]:
    joints = np.full((25, 3), 0.5)
    joints[Joint.ShoulderRight] = SHOULDER
    joints[Joint.ElbowRight] = ELBOW
    joints[Joint.WristRight] = WRIST
    joints[Joint.HandRight] = HAND
    joints[Joint.Head] = HEAD
    return joints.tolist()


def _unit(v: tuple[float, ...]) -> tuple[float, ...]:
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


@pytest.mark.parametrize("method", ["shoulder-hand", "head-hand", "elbow-hand"])
def test_every_field_of_a_reading(method: str) -> None:
    start = {"shoulder-hand": SHOULDER, "head-hand": HEAD, "elbow-hand": ELBOW}[method]
    states = [TRACKED] * 25
    reading = read_arm(_rows(), states, "right", method)

    bones = math.dist(SHOULDER, ELBOW) + math.dist(ELBOW, WRIST) + math.dist(WRIST, HAND)
    dx, dy, dz = (h - s for h, s in zip(HAND, SHOULDER, strict=True))
    reach = math.hypot(dx, dz)
    assert reading.side == "right" and reading.present and reading.tracked
    assert reading.shoulder_y == pytest.approx(SHOULDER[1])
    assert reading.dy == pytest.approx(dy)
    assert reading.reach == pytest.approx(reach)
    assert reading.extension == pytest.approx(math.dist(SHOULDER, HAND) / bones)
    assert reading.elevation_deg == pytest.approx(math.degrees(math.atan2(dy, reach)))
    assert reading.arm_direction == pytest.approx((dx / reach, dz / reach))
    ray = tuple(h - s for h, s in zip(HAND, start, strict=True))
    assert reading.direction == pytest.approx(_unit((ray[0], ray[2])))
    assert reading.ray_origin == pytest.approx(start)
    assert reading.ray_direction == pytest.approx(_unit(ray))


def test_inferred_joints_are_present_but_not_tracked() -> None:
    states = [TRACKED] * 25
    states[Joint.WristRight] = INFERRED
    reading = read_arm(_rows(), states, "right", "shoulder-hand")
    assert reading.present and not reading.tracked


@pytest.mark.parametrize("joint", [Joint.ShoulderRight, Joint.HandRight])
def test_a_missing_joint_leaves_no_reading(joint: Joint) -> None:
    states = [TRACKED] * 25
    states[joint] = NOT_TRACKED
    reading = read_arm(_rows(), states, "right", "shoulder-hand")
    assert not reading.present
    assert reading.direction is None and reading.ray_direction is None
    assert math.isnan(reading.shoulder_y)
    rows = _rows()
    rows[joint] = [math.nan] * 3
    assert not read_arm(rows, [TRACKED] * 25, "right", "shoulder-hand").present


def test_an_arm_straight_up_has_no_floor_direction() -> None:
    rows = _rows()
    rows[Joint.HandRight] = [SHOULDER[0], SHOULDER[1] + 0.6, SHOULDER[2]]
    reading = read_arm(rows, [TRACKED] * 25, "right", "shoulder-hand")
    assert reading.present and reading.elevation_deg == pytest.approx(90.0)
    assert reading.direction is None and reading.arm_direction is None


def test_the_rows_the_recognizer_keeps_hold_every_joint_a_reading_needs() -> None:
    """Bodies keep only their first ROW_JOINTS joints as lists; every reading (and the
    plausibility check) must come out the same from them as from the whole skeleton."""
    rows, states = _rows(), [TRACKED] * 25
    for side in ("left", "right"):
        for method in ("shoulder-hand", "head-hand", "elbow-hand"):
            whole = read_arm(rows, states, side, method)
            kept = read_arm(rows[:ROW_JOINTS], states, side, method)
            assert (kept.dy, kept.reach, kept.extension, kept.elevation_deg) == (
                whole.dy,
                whole.reach,
                whole.extension,
                whole.elevation_deg,
            )
            assert kept.direction == whole.direction and kept.ray_origin == whole.ray_origin
    config = PointbotConfig().body
    assert implausibility(rows[:ROW_JOINTS], 25, config) == implausibility(rows, 25, config)
    rows[Joint.ElbowRight] = [5.0, 5.0, 5.0]  # an impossible arm, judged from the kept rows
    reason = implausibility(rows[:ROW_JOINTS], 25, config)
    assert reason is not None and reason == implausibility(rows, 25, config)
