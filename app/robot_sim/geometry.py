"""Planar geometry for the simulator: headings, swept-disk collision and ray casting.

Everything works on whole arrays of wall segments (``(M, 2, 2)``: M walls, two end points, x/y)
so a step costs a handful of numpy operations however many walls a map has. Collision is solved
in closed form for the whole step's motion (a disk swept along a line against every wall's
capsule), so a fast robot or a large time step cannot tunnel through a thin wall.

Map convention (the paper's top-view map): x east, y north, headings in degrees clockwise from
north, so heading ``h`` points along ``(sin h, cos h)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

_EPS = 1e-12


def heading_vector(heading_deg: float) -> np.ndarray:
    """The unit map vector a heading points along (0 = north = +y, 90 = east = +x)."""
    rad = math.radians(heading_deg)
    return np.array([math.sin(rad), math.cos(rad)])


def vector_heading(vector: np.ndarray) -> float:
    """The heading (0..360, clockwise from north) of a map vector."""
    return math.degrees(math.atan2(float(vector[0]), float(vector[1]))) % 360.0


def angle_diff(a_deg: float, b_deg: float) -> float:
    """Signed smallest rotation from heading ``b`` to heading ``a``, in (-180, 180]."""
    d = (a_deg - b_deg + 180.0) % 360.0 - 180.0
    return 180.0 if d == -180.0 else d


@dataclass(frozen=True, slots=True)
class Contact:
    """Where a moving disk first touched a wall.

    ``fraction`` is how much of the attempted motion was completed (0..1), ``center`` the disk's
    centre at the touch, ``point`` the touched point on the wall, ``wall`` the wall's index.
    """

    fraction: float
    center: np.ndarray
    point: np.ndarray
    wall: int


def closest_points_on_segments(point: np.ndarray, walls: np.ndarray) -> np.ndarray:
    """The point of each wall segment nearest to ``point``: ``(M, 2)``."""
    a, b = walls[:, 0], walls[:, 1]
    ab = b - a
    length2 = np.maximum(np.einsum("ij,ij->i", ab, ab), _EPS)
    u = np.clip(np.einsum("ij,ij->i", point - a, ab) / length2, 0.0, 1.0)
    return a + u[:, None] * ab


def distances_to_walls(point: np.ndarray, walls: np.ndarray) -> np.ndarray:
    """Euclidean distance from ``point`` to each wall segment: ``(M,)``."""
    return np.linalg.norm(closest_points_on_segments(point, walls) - point, axis=1)


def sweep_disk(
    start: np.ndarray, motion: np.ndarray, radius: float, walls: np.ndarray
) -> Contact | None:
    """The first contact of a disk moved from ``start`` by ``motion``, or None if the way is clear.

    A disk touches a segment exactly when its centre reaches the segment's capsule (the segment
    grown by ``radius``), so the sweep is a ray cast of the centre against the capsules: two
    offset lines per wall and a circle at each end point. A disk that already touches a wall
    (within rounding) is blocked only if it moves further in, so it can always back away.
    """
    if walls.size == 0:
        return None
    length = float(np.hypot(*motion))
    if length < _EPS:
        return None
    if distances_to_walls(start, walls).min() > radius + length:
        return None  # nothing within reach this step: skip the exact solve
    a, b = walls[:, 0], walls[:, 1]
    ab = b - a
    seg_len = np.maximum(np.hypot(ab[:, 0], ab[:, 1]), _EPS)
    u = ab / seg_len[:, None]
    n = np.stack([-u[:, 1], u[:, 0]], axis=1)
    rel = start - a
    s0 = np.einsum("ij,ij->i", rel, n)
    dn = n @ motion
    side = np.where(s0 >= 0.0, 1.0, -1.0)
    approaching = dn * side < -_EPS
    with np.errstate(divide="ignore", invalid="ignore"):
        t_line = np.where(approaching, (side * radius - s0) / dn, np.inf)
        t_line = np.where(approaching & (np.abs(s0) <= radius), 0.0, t_line)
        along = np.einsum("ij,ij->i", rel, u) + t_line * (u @ motion)
    t_line = np.where((t_line >= 0.0) & (along >= 0.0) & (along <= seg_len), t_line, np.inf)

    best_t = t_line
    m2 = float(motion @ motion)
    for end in (a, b):
        rel_e = start - end
        half_b = rel_e @ motion
        c = np.einsum("ij,ij->i", rel_e, rel_e) - radius * radius
        disc = half_b * half_b - m2 * c
        moving_in = half_b < 0.0
        with np.errstate(invalid="ignore"):
            root = (-half_b - np.sqrt(np.maximum(disc, 0.0))) / m2
        t_end = np.where((disc >= 0.0) & moving_in, np.maximum(root, 0.0), np.inf)
        t_end = np.where((c <= 0.0) & moving_in, 0.0, t_end)
        best_t = np.minimum(best_t, t_end)

    wall = int(np.argmin(best_t))
    t = float(best_t[wall])
    if not t <= 1.0:
        return None
    center = start + t * motion
    point = closest_points_on_segments(center, walls[wall : wall + 1])[0]
    return Contact(fraction=t, center=center, point=point, wall=wall)


def cast_rays(
    origin: np.ndarray, headings_deg: np.ndarray, walls: np.ndarray, max_range: float
) -> np.ndarray:
    """Distance along each heading from ``origin`` to the nearest wall, capped at ``max_range``.

    This is the simulated range sensor (a laser scanner's beams): what the feedback controller
    may know of the map.
    """
    rad = np.radians(np.asarray(headings_deg, dtype=float))
    dirs = np.stack([np.sin(rad), np.cos(rad)], axis=1)
    if walls.size == 0:
        return np.full(len(dirs), float(max_range))
    a = walls[:, 0]
    e = walls[:, 1] - a
    rel = a - origin
    denom = dirs[:, 0:1] * e[None, :, 1] - dirs[:, 1:2] * e[None, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (rel[None, :, 0] * e[None, :, 1] - rel[None, :, 1] * e[None, :, 0]) / denom
        w = (rel[None, :, 0] * dirs[:, 1:2] - rel[None, :, 1] * dirs[:, 0:1]) / denom
    valid = (np.abs(denom) > _EPS) & (s >= 0.0) & (w >= 0.0) & (w <= 1.0)
    s = np.where(valid, s, np.inf)
    return np.minimum(s.min(axis=1), float(max_range))
