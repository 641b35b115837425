"""Pinhole back-projection and placement against numbers worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.device.camera.projection import (
    Intrinsics,
    deproject,
    estimate_translation,
    sample_depth,
)

# A 640x480 colour camera like a RealSense D435's at that resolution (rounded).
CAMERA = Intrinsics(width=640, height=480, fx=600.0, fy=600.0, cx=320.0, cy=240.0)


def test_deprojection_matches_the_pinhole_model_worked_by_hand():
    pixels = np.array([[320.0, 240.0], [470.0, 90.0], [20.0, 390.0], [620.0, 240.0]])
    depth = np.array([1.5, 2.0, 3.0, 1.2])
    points = deproject(pixels, depth, CAMERA)
    # x = (u - cx) / fx * d, y = (v - cy) / fy * d, z = d:
    # (470, 90) at 2 m: (150/600 * 2, -150/600 * 2) = (0.5, -0.5);
    # (20, 390) at 3 m: (-300/600 * 3, 150/600 * 3) = (-1.5, 0.75); (620, 240) at 1.2 m: 0.6.
    np.testing.assert_allclose(
        points,
        [[0.0, 0.0, 1.5], [0.5, -0.5, 2.0], [-1.5, 0.75, 3.0], [0.6, 0.0, 1.2]],
        atol=1e-12,
    )


def test_deprojection_agrees_with_librealsense_where_it_is_installed():
    rs = pytest.importorskip("pyrealsense2", reason="pyrealsense2 is not installed")
    intrinsics = rs.intrinsics()
    intrinsics.width, intrinsics.height = 640, 480
    intrinsics.fx, intrinsics.fy, intrinsics.ppx, intrinsics.ppy = 615.2, 614.8, 318.4, 243.1
    intrinsics.model = rs.distortion.none
    intrinsics.coeffs = [0.0] * 5
    camera = Intrinsics(640, 480, 615.2, 614.8, 318.4, 243.1)
    for pixel, depth in (((100.0, 50.0), 0.8), ((500.5, 400.25), 2.7), ((318.4, 243.1), 4.0)):
        expected = rs.rs2_deproject_pixel_to_point(intrinsics, list(pixel), depth)
        np.testing.assert_allclose(deproject([pixel], [depth], camera)[0], expected, atol=1e-6)


def test_depth_sampling_takes_the_window_median_and_skips_holes():
    depth = np.full((480, 640), 2.0)
    depth[100:103, 200:203] = [[0.0, 1.0, 1.1], [1.2, 0.0, 1.3], [0.0, 1.4, 5.0]]
    values = sample_depth(depth, np.array([[201.0, 101.0]]), radius=1)
    assert values[0] == pytest.approx(1.25)  # median of 1.0, 1.1, 1.2, 1.3, 1.4, 5.0
    hole = np.zeros((480, 640))
    outside_and_hole = sample_depth(hole, np.array([[10.0, 10.0], [-50.0, 10.0], [700.0, 5.0]]))
    assert np.isnan(outside_and_hole).all()
    # Pixels at the image edge use the part of the window inside it.
    assert sample_depth(depth, np.array([[0.0, 0.0]]))[0] == 2.0


def test_the_field_of_view_gives_the_focal_length():
    camera = Intrinsics.from_fov(640, 480, 60.0)
    assert camera.fx == pytest.approx(320.0 / math.tan(math.radians(30.0)))  # 554.26 px
    assert camera.fx == camera.fy and (camera.cx, camera.cy) == (320.0, 240.0)
    with pytest.raises(ValueError, match="field of view"):
        Intrinsics.from_fov(640, 480, 180.0)


def test_the_translation_fit_recovers_where_a_hip_centred_body_stands():
    rng = np.random.default_rng(3)
    relative = rng.uniform(-0.4, 0.4, (33, 3)) * [1.0, 2.0, 0.5]
    truth = np.array([0.35, -0.2, 2.4])
    placed = relative + truth
    pixels = np.stack(
        [CAMERA.fx * placed[:, 0] / placed[:, 2] + CAMERA.cx,
         CAMERA.fy * placed[:, 1] / placed[:, 2] + CAMERA.cy], axis=1,
    )  # fmt: skip
    weights = np.ones(33)
    np.testing.assert_allclose(estimate_translation(relative, pixels, weights, CAMERA), truth)
    # Unseen landmarks (weight 0) do not count, even when their pixels are nonsense.
    pixels_bad = pixels.copy()
    pixels_bad[:10] = [[5000.0, -3000.0]]
    weights[:10] = 0.0
    np.testing.assert_allclose(estimate_translation(relative, pixels_bad, weights, CAMERA), truth)
    assert estimate_translation(relative, pixels, np.zeros(33), CAMERA) is None
