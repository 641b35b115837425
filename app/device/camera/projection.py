"""Pinhole geometry: pixels and depth back to metres, and placing a hip-centred pose in the room.

Two ways a colour pose gets a place in camera space:

- with depth (RealSense): each landmark's pixel and the depth there, through the colour camera's
  intrinsics (:func:`deproject`, the pinhole model of ``rs2_deproject_pixel_to_point`` without
  distortion, which RealSense colour streams report as none or negligible);
- without depth (a webcam): MediaPipe's *world* landmarks are metres centred on the hips, with
  no camera translation. :func:`estimate_translation` finds the translation that projects them
  onto the landmarks seen in the image through a pinhole with an assumed field of view: a linear
  least-squares fit, cheap enough for every frame. Its distance scales with the true focal length
  and with how close the person's size is to MediaPipe's body prior, so the floor hit is only
  roughly right; directions and the speed (differences of joints) do not depend on it.

All points here are in camera axes (x right, y down, z forward, metres);
:func:`app.device.camera.landmarks.camera_to_kinect` converts them to pointbot's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True, slots=True)
class Intrinsics:
    """A pinhole camera: focal lengths and principal point in pixels, image size."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @classmethod
    def from_fov(cls, width: int, height: int, horizontal_fov_deg: float) -> Intrinsics:
        """A centred pinhole with square pixels and the given horizontal field of view."""
        if not 1.0 <= horizontal_fov_deg <= 170.0:
            raise ValueError(f"horizontal field of view must be 1..170°, got {horizontal_fov_deg}")
        fx = (width / 2.0) / math.tan(math.radians(horizontal_fov_deg) / 2.0)
        return cls(width, height, fx, fx, width / 2.0, height / 2.0)


def deproject(pixels: ArrayLike, depth_m: ArrayLike, intrinsics: Intrinsics) -> np.ndarray:
    """Pixels ``(N, 2)`` (u right, v down) with depths ``(N,)`` (metres along z) -> ``(N, 3)``."""
    pixels = np.asarray(pixels, dtype=np.float64).reshape(-1, 2)
    depth = np.asarray(depth_m, dtype=np.float64).reshape(-1)
    x = (pixels[:, 0] - intrinsics.cx) / intrinsics.fx * depth
    y = (pixels[:, 1] - intrinsics.cy) / intrinsics.fy * depth
    return np.stack([x, y, depth], axis=1)


def sample_depth(depth_m: ArrayLike, pixels: ArrayLike, radius: int = 2) -> np.ndarray:
    """The median valid depth in a ``(2r+1)²`` window at each pixel; NaN where none is valid.

    A depth image has holes (0) at edges and on dark or shiny surfaces, and a single pixel at a
    thin wrist may hit the wall behind it; the median of a small window survives both better.
    """
    depth_m = np.asarray(depth_m, dtype=np.float64)
    height, width = depth_m.shape
    pixels = np.asarray(pixels, dtype=np.float64).reshape(-1, 2)
    out = np.full(len(pixels), np.nan)
    for i, (u, v) in enumerate(pixels):
        if not (math.isfinite(u) and math.isfinite(v)):
            continue
        col, row = round(u), round(v)
        if not (0 <= col < width and 0 <= row < height):
            continue
        window = depth_m[
            max(row - radius, 0) : row + radius + 1, max(col - radius, 0) : col + radius + 1
        ]
        valid = window[np.isfinite(window) & (window > 0)]
        if valid.size:
            out[i] = float(np.median(valid))
    return out


def estimate_translation(
    relative: ArrayLike,
    pixels: ArrayLike,
    weights: ArrayLike,
    intrinsics: Intrinsics,
    min_points: int = 4,
) -> np.ndarray | None:
    """The translation ``t`` that best projects ``relative + t`` onto ``pixels``, or None.

    ``relative`` is ``(N, 3)`` camera-axis metres around any origin (MediaPipe's hips),
    ``pixels`` ``(N, 2)``; only points with ``weights > 0`` count, weighted. Each point gives
    two equations linear in ``t``: ``fx (X + tx) = (u - cx)(Z + tz)`` and likewise for v.
    None when fewer than ``min_points`` points count or the fit puts the person behind the
    camera.
    """
    relative = np.asarray(relative, dtype=np.float64)
    pixels = np.asarray(pixels, dtype=np.float64)
    weights = np.asarray(weights, dtype=np.float64)
    use = (weights > 0) & np.isfinite(relative).all(axis=1) & np.isfinite(pixels).all(axis=1)
    if int(use.sum()) < min_points:
        return None
    p, uv, w = relative[use], pixels[use], np.sqrt(weights[use])
    du = uv[:, 0] - intrinsics.cx
    dv = uv[:, 1] - intrinsics.cy
    zeros = np.zeros_like(du)
    rows_u = np.stack([np.full_like(du, intrinsics.fx), zeros, -du], axis=1)
    rows_v = np.stack([zeros, np.full_like(dv, intrinsics.fy), -dv], axis=1)
    rhs_u = du * p[:, 2] - intrinsics.fx * p[:, 0]
    rhs_v = dv * p[:, 2] - intrinsics.fy * p[:, 1]
    a = np.concatenate([rows_u * w[:, None], rows_v * w[:, None]])
    b = np.concatenate([rhs_u * w, rhs_v * w])
    solution, *_ = np.linalg.lstsq(a, b, rcond=None)
    if not np.isfinite(solution).all() or solution[2] <= 0.1:
        return None
    return solution
