"""Where things are in the viser world: the room on the floor, the diagrams on a wall behind it.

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

#: The diagrams hang on a wall behind the sensor, facing the room: apart from the floor where the
#: sensor, the people and the rays are, so neither crosses the other in any view (the field of
#: view lies on the floor, passers-by walk on it, rays start at shoulder height and end within
#: the room). Each panel is a frame whose local x is east, local y north (up the wall) and
#: local z out of the wall, towards the room: a map hung north up, read from the room.
WALL_Y = 1.2
#: Rotation of a panel's frame: local (x, y, z) -> world (x, z, -y) (90° about world x).
PANEL_WXYZ = (math.sqrt(0.5), math.sqrt(0.5), 0.0, 0.0)
#: The top-view diagram (the paper's Figure 3): the disc's centre on the wall and its radius (m).
TOPVIEW_POSITION = np.array([-2.0, WALL_Y, 3.1])
TOPVIEW_CENTER = np.array([0.0, 0.0, 0.01])
TOPVIEW_RADIUS_M = 0.85
#: The hallway drawing: panel metres per map pixel, and where on the wall the map's (0, 0) lies.
HALLWAY_SCALE = 0.04
HALLWAY_POSITION = np.array([0.75, WALL_Y, 1.7])
HALLWAY_ORIGIN = np.zeros(3)


def panel_to_world(points: np.ndarray, position: np.ndarray) -> np.ndarray:
    """Points in a panel's frame ``(..., 3)`` -> world points (what the browser draws)."""
    points = np.asarray(points, dtype=np.float64)
    x, y, z = points[..., 0], points[..., 1], points[..., 2]
    return np.stack([x, -z, y], axis=-1) + position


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


def map_to_panel(points: np.ndarray, z: float = 0.0) -> np.ndarray:
    """Hallway map pixels ``(..., 2)`` (x east, y north) -> points in the hallway panel's frame
    ``(..., 3)``, ``z`` out of the wall (see :func:`panel_to_world`)."""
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
