"""The synthetic human: proportions, exact pointing geometry, timing and ground truth."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.device.synthetic import (
    ACTION_KINDS,
    BODY_PRESETS,
    EverydayAction,
    Placement,
    PointingMotion,
    SyntheticPerson,
    VirtualOperator,
    gesture_truth,
    minimum_jerk,
    natural_arm,
)
from app.device.synthetic.body_model import Pose, forward_kinematics, heading_vector
from app.device.synthetic.motions import speed_hand_offset
from app.pipeline.skeleton import ARM_JOINTS, BONES, Joint


def top_view_heading(body, arm: str) -> float:
    shoulder, _, _, hand = ARM_JOINTS[arm]
    d = body.joint(hand) - body.joint(shoulder)
    return math.degrees(math.atan2(d[0], -d[2])) % 360.0


def test_minimum_jerk_profile() -> None:
    assert minimum_jerk(0.0) == 0.0
    assert minimum_jerk(1.0) == 1.0
    assert minimum_jerk(0.5) == pytest.approx(0.5)
    assert minimum_jerk(-1.0) == 0.0 and minimum_jerk(2.0) == 1.0
    # Zero velocity at both ends: the profile is flat there.
    assert minimum_jerk(1e-3) < 1e-8
    assert 1.0 - minimum_jerk(1 - 1e-3) < 1e-8


@pytest.mark.parametrize("preset", sorted(BODY_PRESETS))
def test_rest_pose_is_a_plausible_kinect_skeleton(preset: str) -> None:
    shape = BODY_PRESETS[preset]
    placement = Placement(x_m=0.3, z_m=2.5)
    joints = forward_kinematics(shape, placement, Pose())
    assert np.isfinite(joints).all()
    # Facing the sensor: the person's left shoulder has the smaller X (the sensor's right).
    assert joints[Joint.ShoulderLeft, 0] < joints[Joint.ShoulderRight, 0]
    assert joints[Joint.Head, 1] > joints[Joint.Neck, 1] > joints[Joint.ShoulderLeft, 1]
    assert joints[Joint.ShoulderLeft, 1] > joints[Joint.SpineBase, 1] > joints[Joint.KneeLeft, 1]
    assert joints[Joint.FootLeft, 1] == pytest.approx(placement.floor_y_m + 0.02 * shape.height_m)
    # Arm bones have exactly the shape's lengths.
    upper = np.linalg.norm(joints[Joint.ElbowRight] - joints[Joint.ShoulderRight])
    fore = np.linalg.norm(joints[Joint.WristRight] - joints[Joint.ElbowRight])
    assert upper == pytest.approx(shape.upper_arm_m)
    assert fore == pytest.approx(shape.forearm_m)
    # Within the recognizer's plausibility ranges (torso 0.35..1.0 m, arm bones 0.12..0.5 m).
    torso = np.linalg.norm(joints[Joint.Head] - joints[Joint.SpineBase])
    assert 0.35 < torso < 1.0
    for a, b in BONES:
        assert 0.01 < np.linalg.norm(joints[a] - joints[b]) < 0.6


@pytest.mark.parametrize("heading", [0.0, 45.0, 90.0, 135.0, -45.0, -90.0, -135.0, 10.0, 200.0])
@pytest.mark.parametrize("facing", [0.0, 30.0])
def test_pointing_offset_has_the_exact_heading(heading: float, facing: float) -> None:
    person = SyntheticPerson(placement=Placement(facing_deg=facing))
    arm = natural_arm(heading, facing)
    motion = PointingMotion(heading, arm, elevation_deg=5.0)
    body = person.body(motion, motion.raise_s + 0.5, 0.0)
    assert top_view_heading(body, arm) == pytest.approx(heading % 360.0, abs=1e-9)
    # The arm is straight: shoulder->hand is the arm's full reach.
    shoulder, _, _, hand = ARM_JOINTS[arm]
    reach = np.linalg.norm(body.joint(hand) - body.joint(shoulder))
    assert reach == pytest.approx(person.shape.arm_reach_m, rel=1e-6)


def test_heading_vector_convention() -> None:
    assert heading_vector(0.0) == pytest.approx([0.0, 0.0, -1.0])  # north is -Z
    assert heading_vector(90.0) == pytest.approx([1.0, 0.0, 0.0])  # east is +X
    assert natural_arm(90.0) == "right" and natural_arm(-90.0) == "left"


@pytest.mark.parametrize("height", [-0.6, -0.3, 0.0, 0.2])
def test_speed_hand_reaches_the_requested_height(height: float) -> None:
    person = SyntheticPerson()
    motion = PointingMotion(0.0, "right", speed_hand_height_m=height)
    body = person.body(motion, motion.raise_s * 1.6, 0.0)
    achieved = body.joint(Joint.HandLeft)[1] - body.joint(Joint.Head)[1]
    assert achieved == pytest.approx(height, abs=1e-9)


def test_unreachable_speed_height_is_clamped_and_reported() -> None:
    shape = BODY_PRESETS["medium"]
    _, achieved = speed_hand_offset(shape, Placement(), "left", 0.6)
    assert achieved < 0.6
    assert achieved == pytest.approx(0.97 * shape.arm_reach_m - shape.head_above_shoulder_m)


def test_gesture_truth_matches_the_rendered_frames() -> None:
    op = VirtualOperator()
    g = op.point(45.0, t0=2.0, speed_hand_height_m=0.0)
    truth = g.truth
    assert truth.heading_deg == 45.0 and truth.arm == "right"
    assert 2.0 < truth.t_band_enter < truth.t_band_enter_frame < 2.0 + 0.9
    assert truth.t_band_enter_frame - truth.t_band_enter < 1 / 30
    assert truth.t_lower < truth.t_band_exit < truth.t_end
    for frame in g.frames:
        body = frame.bodies[0]
        dy = body.joint(Joint.HandRight)[1] - body.joint(Joint.ShoulderRight)[1]
        inside = abs(dy) <= truth.tolerance_m
        expected = truth.t_band_enter <= frame.t <= truth.t_band_exit
        assert inside == expected, frame.t
    # Frames sit on the grid t0 + k/30 and the next rendering continues it.
    assert [f.t for f in g.frames[:3]] == pytest.approx([2.0, 2.0 + 1 / 30, 2.0 + 2 / 30])
    assert g.t_next == pytest.approx(2.0 + len(g.frames) / 30)


def test_aim_error_is_applied_and_reported() -> None:
    g = VirtualOperator().point(30.0, t0=0.0, aim_error_deg=-4.0)
    assert g.truth.intended_heading_deg == 30.0
    assert g.truth.heading_deg == 26.0 and g.truth.aim_error_deg == -4.0
    body = g.frames[50].bodies[0]
    assert top_view_heading(body, "right") == pytest.approx(26.0, abs=1e-9)


def test_gesture_out_of_the_band_is_refused() -> None:
    with pytest.raises(ValueError, match="never be detected"):
        gesture_truth(PointingMotion(0.0, elevation_deg=40.0), SyntheticPerson(), 0.0)


@pytest.mark.parametrize("kind", ACTION_KINDS)
def test_everyday_actions_bring_a_hand_into_the_shoulder_band(kind: str) -> None:
    """These are negatives *because* they fool the paper's criterion: a hand held at shoulder
    height for over a second."""
    person = SyntheticPerson()
    action = EverydayAction(kind, 6.0)  # type: ignore[arg-type]
    inside = []
    for k in range(int(6.0 * 30)):
        body = person.body(action, k / 30, k / 30)
        dys = [
            abs(body.joint(hand)[1] - body.joint(shoulder)[1])
            for shoulder, _, _, hand in ARM_JOINTS.values()
        ]
        inside.append(min(dys) <= 0.13)
    run = longest = 0
    for flag in inside:
        run = run + 1 if flag else 0
        longest = max(longest, run)
    assert longest >= 45, f"{kind}: hand in band for only {longest} frames"


def test_rendering_is_reproducible() -> None:
    from app.device.synthetic import SensorNoise

    a = VirtualOperator(noise=SensorNoise(), seed=7).point(60.0, t0=0.0).frames
    b = VirtualOperator(noise=SensorNoise(), seed=7).point(60.0, t0=0.0).frames
    c = VirtualOperator(noise=SensorNoise(), seed=8).point(60.0, t0=0.0).frames
    assert [f.t for f in a] == [f.t for f in b]
    assert all(
        np.array_equal(x.bodies[0].joints, y.bodies[0].joints, equal_nan=True)
        for x, y in zip(a, b, strict=True)
    )
    assert not np.allclose(a[10].bodies[0].joints, c[10].bodies[0].joints, equal_nan=True)
