"""MediaPipe's 33 landmarks onto the 25 Kinect v2 joints: on constructed arrays and a real photo."""

from __future__ import annotations

import numpy as np
import pytest

from app.device.camera.landmarks import (
    APPROXIMATED_JOINTS,
    DIRECT_JOINTS,
    LANDMARK_INDEX,
    NUM_LANDMARKS,
    VisibilityThresholds,
    camera_to_kinect,
    landmarks_to_joints,
    pose_body,
    tracking_states,
)
from app.device.camera.projection import Intrinsics, estimate_translation
from app.pipeline.skeleton import INFERRED, NOT_TRACKED, NUM_JOINTS, TRACKED, Joint
from tests.camera_support import cameraman_rgb, require_camera_extra


def _landmarks(seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-0.8, 0.8, (NUM_LANDMARKS, 3))


def L(name: str) -> int:
    return LANDMARK_INDEX[name]


def test_every_kinect_joint_is_mapped_either_directly_or_documented_as_approximated():
    assert set(DIRECT_JOINTS) | set(APPROXIMATED_JOINTS) == set(Joint)
    assert not set(DIRECT_JOINTS) & set(APPROXIMATED_JOINTS)
    assert len(DIRECT_JOINTS) == 12 and len(APPROXIMATED_JOINTS) == 13


def test_the_mapping_follows_the_stated_rules_exactly():
    points = _landmarks()
    joints, tracking = landmarks_to_joints(points, np.full(NUM_LANDMARKS, TRACKED, np.int8))
    assert joints.shape == (NUM_JOINTS, 3) and (tracking == TRACKED).all()
    for joint, name in DIRECT_JOINTS.items():
        np.testing.assert_array_equal(joints[joint], points[L(name)])
    head = (points[L("left_ear")] + points[L("right_ear")]) / 2
    neck_base = (points[L("left_shoulder")] + points[L("right_shoulder")]) / 2
    hips = (points[L("left_hip")] + points[L("right_hip")]) / 2
    np.testing.assert_allclose(joints[Joint.Head], head)
    np.testing.assert_allclose(joints[Joint.SpineShoulder], neck_base)
    np.testing.assert_allclose(joints[Joint.Neck], neck_base + 0.36 * (head - neck_base))
    np.testing.assert_allclose(joints[Joint.SpineBase], hips)
    np.testing.assert_allclose(joints[Joint.SpineMid], hips + 0.48 * (neck_base - hips))
    wrist, index, pinky = (points[L(f"right_{n}")] for n in ("wrist", "index", "pinky"))
    np.testing.assert_allclose(joints[Joint.HandRight], (wrist + index + pinky) / 3)
    np.testing.assert_allclose(joints[Joint.HandTipRight], index + 0.5 * (index - wrist))
    np.testing.assert_array_equal(joints[Joint.ThumbLeft], points[L("left_thumb")])
    np.testing.assert_array_equal(joints[Joint.FootLeft], points[L("left_foot_index")])


def test_visibility_becomes_tracked_inferred_or_absent_and_built_joints_take_the_weakest():
    thresholds = VisibilityThresholds(tracked=0.5, inferred=0.1)
    visibility = np.full(NUM_LANDMARKS, 0.9)
    visibility[L("right_pinky")] = 0.3  # inferred: the hand built from it is inferred too
    visibility[L("left_ankle")] = 0.05  # not tracked: absent
    visibility[L("left_ear")] = 0.5  # exactly at the threshold: tracked
    states = tracking_states(visibility, thresholds)
    assert states[L("right_pinky")] == INFERRED and states[L("left_ankle")] == NOT_TRACKED
    body = pose_body("7", _landmarks(), visibility, thresholds)
    assert body.id == "7"
    assert body.tracking[Joint.HandRight] == INFERRED
    assert body.tracking[Joint.HandTipRight] == TRACKED  # wrist and index only
    assert body.tracking[Joint.WristRight] == TRACKED
    assert body.tracking[Joint.AnkleLeft] == NOT_TRACKED
    assert np.isnan(body.joints[Joint.AnkleLeft]).all()
    assert body.tracking[Joint.Head] == TRACKED
    with pytest.raises(ValueError, match="inferred <= tracked"):
        VisibilityThresholds(tracked=0.2, inferred=0.4)


def test_camera_axes_become_kinect_axes_x_and_y_flip():
    np.testing.assert_array_equal(
        camera_to_kinect(np.array([[0.5, -0.25, 2.0]])), [[-0.5, 0.25, 2.0]]
    )
    with pytest.raises(ValueError, match="33 landmarks"):
        landmarks_to_joints(np.zeros((25, 3)), np.zeros(25, np.int8))


@pytest.fixture(scope="module")
def photo():
    require_camera_extra()
    from app.device.camera.pose import PoseEstimator

    rgb = cameraman_rgb()
    estimator = PoseEstimator("full", video=False)
    try:
        landmarks = estimator.estimate(rgb)
    finally:
        estimator.close()
    assert landmarks is not None, "MediaPipe found no person in the cameraman photo"
    return rgb, landmarks


def test_mediapipe_sees_the_cameraman_and_his_arms_but_not_his_left_foot(photo):
    rgb, marks = photo
    assert rgb.shape == (512, 512, 3)
    assert marks.world.shape == (33, 3) and marks.pixels.shape == (33, 2)
    for name in ("nose", "left_shoulder", "right_shoulder", "right_elbow", "right_wrist"):
        assert marks.visibility[L(name)] > 0.9, name
    assert marks.visibility[L("left_elbow")] > 0.5  # behind the camera body, still seen
    assert marks.visibility[L("left_ankle")] < 0.1
    # World landmarks are hip-centred metres.
    hips = (marks.world[L("left_hip")] + marks.world[L("right_hip")]) / 2
    np.testing.assert_allclose(hips, 0.0, atol=0.02)
    # His left shoulder is on the image's right: he faces the camera.
    assert marks.pixels[L("left_shoulder"), 0] > marks.pixels[L("right_shoulder"), 0] + 50


def test_the_cameraman_as_a_kinect_body_has_human_proportions_and_kinect_handedness(photo):
    _rgb, marks = photo
    intrinsics = Intrinsics.from_fov(512, 512, 60.0)
    weights = np.where(marks.visibility >= 0.5, marks.visibility, 0.0)
    translation = estimate_translation(marks.world, marks.pixels, weights, intrinsics)
    assert translation is not None
    assert 0.6 < translation[2] < 3.0  # in front of the camera, at a photo's distance
    body = pose_body("1", marks.world + translation, marks.visibility)

    # Placed so that the landmarks project back near where MediaPipe saw them (the world
    # landmarks are a 3D guess of the shape, so not exactly: median 12 px on this 512 px photo).
    placed = marks.world + translation
    projected = np.stack(
        [intrinsics.fx * placed[:, 0] / placed[:, 2] + intrinsics.cx,
         intrinsics.fy * placed[:, 1] / placed[:, 2] + intrinsics.cy], axis=1,
    )  # fmt: skip
    error_px = np.hypot(*(projected - marks.pixels).T)[weights > 0]
    assert np.median(error_px) < 20 and np.sqrt(np.mean(error_px**2)) < 30

    joints, tracking = body.joints, body.tracking
    for joint in (Joint.Head, Joint.ShoulderLeft, Joint.ElbowLeft, Joint.WristLeft,
                  Joint.HandLeft, Joint.ShoulderRight, Joint.ElbowRight, Joint.HandRight,
                  Joint.SpineShoulder, Joint.SpineBase):  # fmt: skip
        assert tracking[joint] == TRACKED, joint.name
    assert tracking[Joint.AnkleLeft] == NOT_TRACKED and np.isnan(joints[Joint.AnkleLeft]).all()
    assert tracking[Joint.KneeLeft] == INFERRED  # half hidden behind the tripod
    # Kinect axes: Y up (head above the shoulders above the hips), X to the sensor's left, so
    # the left shoulder of a person facing the sensor has the smaller X.
    assert joints[Joint.Head, 1] > joints[Joint.SpineShoulder, 1] > joints[Joint.SpineBase, 1]
    assert joints[Joint.ShoulderLeft, 0] < joints[Joint.ShoulderRight, 0]
    shoulder_width = np.linalg.norm(joints[Joint.ShoulderLeft] - joints[Joint.ShoulderRight])
    upper_arm = np.linalg.norm(joints[Joint.ShoulderRight] - joints[Joint.ElbowRight])
    torso = np.linalg.norm(joints[Joint.SpineShoulder] - joints[Joint.SpineBase])
    assert 0.25 < shoulder_width < 0.45
    assert 0.18 < upper_arm < 0.40
    assert 0.35 < torso < 0.65
    # His hands hold the camera up at face height, in front of his shoulders.
    assert joints[Joint.HandLeft, 1] > joints[Joint.ElbowLeft, 1]
    assert joints[Joint.HandLeft, 2] < joints[Joint.ShoulderLeft, 2]
