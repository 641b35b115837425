"""Camera poses of the 3D view: the default framing and the presets offered as GUI buttons.

The same pinhole model the browser uses (three.js: vertical field of view, +z up) projects the
scene's own geometry, so a test can check from the numbers alone that what matters is on
screen and that the room and the diagrams do not overlap.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from app.scene.coords import (
    HALLWAY_POSITION,
    TOPVIEW_POSITION,
    TOPVIEW_RADIUS_M,
    WALL_Y,
    panel_to_world,
)


@dataclass(frozen=True, slots=True)
class CameraPose:
    """Where the camera is, what it looks at, and its vertical field of view."""

    position: tuple[float, float, float]
    look_at: tuple[float, float, float]
    fov_deg: float = 50.0


#: From behind the operator (south), high enough to see the floor of the room in front of the
#: wall with the two boards: the room in the lower half, the diagrams above it, all left of the
#: GUI panel.
OVERVIEW = CameraPose(position=(2.3, -8.9, 4.4), look_at=(0.75, -0.6, 1.65), fov_deg=44.0)

#: The presets, by the label of their GUI button.
PRESETS: dict[str, CameraPose] = {
    "Overview": OVERVIEW,
    "Person": CameraPose(position=(1.6, -5.6, 2.3), look_at=(0.0, -1.6, 1.0)),
    "Top view": CameraPose(
        position=(float(TOPVIEW_POSITION[0]) + 0.35, WALL_Y - 4.6, float(TOPVIEW_POSITION[2])),
        look_at=(float(TOPVIEW_POSITION[0]) + 0.35, WALL_Y, float(TOPVIEW_POSITION[2])),
    ),
    "Hallway": CameraPose(
        position=(
            float(HALLWAY_POSITION[0]) + 1.35,
            WALL_Y - 5.4,
            float(HALLWAY_POSITION[2]) + 1.45,
        ),
        look_at=(float(HALLWAY_POSITION[0]) + 1.35, WALL_Y, float(HALLWAY_POSITION[2]) + 1.45),
    ),
}


def project(
    points: np.ndarray, pose: CameraPose, width: int, height: int
) -> tuple[np.ndarray, np.ndarray]:
    """Pixel coordinates ``(N, 2)`` (x right, y down) of world points, and which are in front."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    eye = np.asarray(pose.position, dtype=np.float64)
    forward = np.asarray(pose.look_at, dtype=np.float64) - eye
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    rel = points - eye
    depth = rel @ forward
    tan_half = math.tan(math.radians(pose.fov_deg) / 2)
    aspect = width / height
    with np.errstate(divide="ignore", invalid="ignore"):
        ndc_x = (rel @ right) / (depth * tan_half * aspect)
        ndc_y = (rel @ up) / (depth * tan_half)
    pixels = np.stack([(0.5 + 0.5 * ndc_x) * width, (0.5 - 0.5 * ndc_y) * height], axis=1)
    return pixels, depth > 0.05


def screen_box(
    points: np.ndarray, pose: CameraPose, width: int, height: int
) -> tuple[float, float, float, float] | None:
    """The pixel bounding box (left, top, right, bottom) of points in front of the camera."""
    pixels, front = project(points, pose, width, height)
    if not front.any():
        return None
    shown = pixels[front]
    return (
        float(shown[:, 0].min()),
        float(shown[:, 1].min()),
        float(shown[:, 0].max()),
        float(shown[:, 1].max()),
    )


def topview_outline(samples: int = 48) -> np.ndarray:
    """World points around the top-view diagram: its rose and compass letters."""
    angles = np.linspace(0.0, 2 * math.pi, samples, endpoint=False)
    r = TOPVIEW_RADIUS_M + 0.3
    return np.stack(
        [
            TOPVIEW_POSITION[0] + r * np.sin(angles),
            np.full(samples, TOPVIEW_POSITION[1]),
            TOPVIEW_POSITION[2] + r * np.cos(angles),
        ],
        axis=1,
    )


def board_corners(extent: tuple[np.ndarray, np.ndarray], position: np.ndarray) -> np.ndarray:
    """The four world corners of a diagram's board, from its extent in the panel's frame."""
    low, high = extent
    corners = np.array(
        [[x, y, 0.0] for x in (low[0], high[0]) for y in (low[1], high[1])], dtype=np.float64
    )
    return panel_to_world(corners, position)
