"""The RealSense source: frame conversion on recorded colour + depth arrays, and no camera here."""

from __future__ import annotations

import time

import numpy as np
import pytest

from app.device.camera.landmarks import LANDMARK_INDEX
from app.device.camera.projection import Intrinsics
from app.pipeline.skeleton import INFERRED, TRACKED, Joint
from tests.camera_support import cameraman_rgb, require_camera_extra

# The colour camera the arrays were "recorded" with: 512x512, 500 px focal length, centred.
CAMERA = Intrinsics(width=512, height=512, fx=500.0, fy=500.0, cx=256.0, cy=256.0)
WALL_M = 2.5


@pytest.fixture(scope="module")
def recorded():
    """A colour image and a depth image aligned to it (a person 2.5 m away, flat as a poster),
    and the landmarks MediaPipe finds in the colour image."""
    require_camera_extra()
    from app.device.camera.pose import PoseEstimator

    rgb = cameraman_rgb()
    depth = np.full(rgb.shape[:2], WALL_M)
    estimator = PoseEstimator("full", video=False)
    try:
        landmarks = estimator.estimate(rgb)
    finally:
        estimator.close()
    assert landmarks is not None
    return rgb, depth, landmarks


def _kinect_from_pixel(u: float, v: float, depth: float) -> list[float]:
    """Pinhole by hand, then Kinect axes: X = -(u - cx) / fx * d, Y = -(v - cy) / fy * d."""
    return [-(u - CAMERA.cx) / CAMERA.fx * depth, -(v - CAMERA.cy) / CAMERA.fy * depth, depth]


def test_landmarks_are_back_projected_with_the_depth_under_them(recorded):
    from app.device.camera.realsense import realsense_body

    _rgb, depth, marks = recorded
    body = realsense_body(marks, depth, CAMERA, max_gap_m=10.0)
    pairs = ((Joint.ShoulderLeft, "left_shoulder"), (Joint.ElbowRight, "right_elbow"),
             (Joint.WristRight, "right_wrist"), (Joint.HipLeft, "left_hip"))  # fmt: skip
    for joint, name in pairs:
        u, v = marks.pixels[LANDMARK_INDEX[name]]
        np.testing.assert_allclose(body.joints[joint], _kinect_from_pixel(u, v, WALL_M), atol=1e-9)
        assert body.tracking[joint] == TRACKED
    # A built joint is built from back-projected landmarks: the head between the ears.
    ears = [marks.pixels[LANDMARK_INDEX[n]] for n in ("left_ear", "right_ear")]
    head = np.mean([_kinect_from_pixel(u, v, WALL_M) for u, v in ears], axis=0)
    np.testing.assert_allclose(body.joints[Joint.Head], head, atol=1e-9)
    assert body.joints[Joint.ShoulderLeft, 0] < body.joints[Joint.ShoulderRight, 0]


def test_a_landmark_without_depth_takes_the_body_shape_and_is_inferred(recorded):
    from app.device.camera.realsense import realsense_body

    _rgb, depth, marks = recorded
    holed = depth.copy()
    u, v = np.round(marks.pixels[LANDMARK_INDEX["right_wrist"]]).astype(int)
    holed[v - 2 : v + 3, u - 2 : u + 3] = 0.0  # no depth at the wrist (a shiny watch)
    body = realsense_body(marks, holed, CAMERA, max_gap_m=10.0)
    # The shape is placed by the median offset between measured and world landmarks over the
    # well-seen landmarks with depth.
    inside = ((marks.pixels >= -0.5) & (marks.pixels < 511.5)).all(axis=1)
    seen = (marks.visibility >= 0.5) & inside
    seen[LANDMARK_INDEX["right_wrist"]] = False
    measured = np.array([[(p[0] - 256.0) / 500.0 * WALL_M, (p[1] - 256.0) / 500.0 * WALL_M,
                          WALL_M] for p in marks.pixels])  # fmt: skip
    offset = np.median(measured[seen] - marks.world[seen], axis=0)
    wrist = marks.world[LANDMARK_INDEX["right_wrist"]] + offset
    np.testing.assert_allclose(body.joints[Joint.WristRight], wrist * [-1, -1, 1], atol=1e-9)
    assert body.tracking[Joint.WristRight] == INFERRED
    assert body.tracking[Joint.HandRight] == INFERRED  # built from the wrist
    assert body.tracking[Joint.ElbowRight] == TRACKED


def test_depth_from_the_wall_behind_a_joint_is_not_believed(recorded):
    from app.device.camera.realsense import realsense_body

    _rgb, depth, marks = recorded
    behind = depth.copy()
    u, v = np.round(marks.pixels[LANDMARK_INDEX["left_elbow"]]).astype(int)
    behind[v - 6 : v + 7, u - 6 : u + 7] = WALL_M + 1.5  # the depth pixel missed the thin arm
    body = realsense_body(marks, behind, CAMERA, max_gap_m=0.6)
    assert body.tracking[Joint.ElbowLeft] == INFERRED
    assert abs(body.joints[Joint.ElbowLeft, 2] - WALL_M) < 0.6
    assert body.tracking[Joint.ShoulderLeft] == TRACKED


def test_a_frame_converts_colour_and_aligned_depth_and_refuses_unaligned_depth(recorded):
    from app.device.camera.pose import PoseEstimator
    from app.device.camera.realsense import realsense_frame

    rgb, depth, _marks = recorded
    estimator = PoseEstimator("full", video=False)
    try:
        frame = realsense_frame(4.25, rgb, depth, CAMERA, estimator)
        assert frame.t == 4.25 and len(frame.bodies) == 1
        # Flat as a poster, the depth disagrees with the body's 3D shape here and there, so
        # the hips may be placed by the shape: near the wall, not on it.
        assert frame.bodies[0].joints[Joint.SpineBase, 2] == pytest.approx(WALL_M, abs=0.5)
        empty = realsense_frame(4.3, np.zeros_like(rgb), depth, CAMERA, estimator)
        assert empty.bodies == ()
        with pytest.raises(ValueError, match="not aligned to colour"):
            realsense_frame(4.4, rgb, depth[:480], CAMERA, estimator)
    finally:
        estimator.close()


def _wait_for_error(source) -> str:
    source.start()
    deadline = time.monotonic() + 10.0
    while source.status().last_error is None and time.monotonic() < deadline:
        assert source.read(0.1) is None
    status = source.status()
    source.stop()
    assert not status.connected and status.frames == 0
    return status.last_error or ""


def test_without_pyrealsense2_the_source_reports_what_to_install(recorded):
    from app.device.registry import open_source

    def missing():
        raise ImportError("No module named 'pyrealsense2'")

    error = _wait_for_error(open_source("realsense", loader=missing, retry_s=0.1))
    assert "pyrealsense2 is not installed" in error
    assert "pip install 'pointbot[realsense]'" in error


def test_without_a_camera_the_source_says_none_is_connected(recorded):
    pytest.importorskip("pyrealsense2", reason="pyrealsense2 is not installed")
    from app.device.registry import open_source

    source = open_source("realsense")
    assert type(source).__name__ == "RealSenseSource"
    assert "no RealSense camera connected" in _wait_for_error(source)
