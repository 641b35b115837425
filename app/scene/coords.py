"""Where things are in the viser world: one frame for the room, the diagrams and the hallway.

The world is Z-up metres with the floor at z = 0, x east and y north: the paper's top-view map
lifted into 3D. Kinect camera space (X to the sensor's left, Y up, Z along the view) maps into it
through the sensor's pose: with the paper's pose (facing south, yaw 0) camera +X is east and
camera −Z is north, the sensor stands at the origin ``SENSOR_HEIGHT_M`` above the floor. A
sensor yaw rotates the room clockwise about the sensor, as it rotates every heading.
"""

from __future__ import annotations

import math

import numpy as np

#: The sensor's height above the floor (m): the synthetic scene's floor is at camera y = −0.9.
SENSOR_HEIGHT_M = 0.9
#: The top-view diagram (the paper's Figure 3): its centre on the floor and its radius (m).
TOPVIEW_CENTER = np.array([-2.3, -2.5, 0.01])
TOPVIEW_RADIUS_M = 0.85
#: The hallway drawing: world metres per map pixel, and where the map's (0, 0) lies.
HALLWAY_SCALE = 0.055
HALLWAY_ORIGIN = np.array([1.35, -5.7, 0.0])


def camera_to_world(points: np.ndarray, yaw_deg: float = 0.0) -> np.ndarray:
    """Camera-space points ``(..., 3)`` -> world points ``(..., 3)`` (NaN stays NaN)."""
    points = np.asarray(points, dtype=np.float64)
    east, north, up = points[..., 0], -points[..., 2], points[..., 1] + SENSOR_HEIGHT_M
    if yaw_deg:
        c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
        east, north = east * c + north * s, -east * s + north * c
    return np.stack([east, north, up], axis=-1)


def sensor_rotation(yaw_deg: float = 0.0) -> np.ndarray:
    """The sensor's orientation as an OpenCV camera (x right, y down, z forward) in the world."""
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    forward = np.array([-s, -c, 0.0])  # heading 180 + yaw
    down = np.array([0.0, 0.0, -1.0])
    right = np.cross(down, forward)
    return np.stack([right, down, forward], axis=1)


def map_to_world(points: np.ndarray, z: float = 0.0) -> np.ndarray:
    """Hallway map pixels ``(..., 2)`` (x east, y north) -> world points ``(..., 3)``."""
    points = np.asarray(points, dtype=np.float64)
    xy = points * HALLWAY_SCALE + HALLWAY_ORIGIN[:2]
    return np.concatenate([xy, np.full((*xy.shape[:-1], 1), z + HALLWAY_ORIGIN[2])], axis=-1)


def heading_to_world(heading_deg: float) -> np.ndarray:
    """A map heading (clockwise from north) as a world unit vector on the floor."""
    h = math.radians(heading_deg)
    return np.array([math.sin(h), math.cos(h), 0.0])


def yaw_wxyz(heading_deg: float) -> tuple[float, float, float, float]:
    """The quaternion turning a node's +y axis to a map heading (rotation about world z)."""
    angle = -math.radians(heading_deg)
    return (math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2))
