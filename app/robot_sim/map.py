"""Hallway maps: a corridor centre line and width as data, walls derived from them.

A map file is JSON with ``name``, ``corridor_width`` and ``path`` (the centre line's vertices,
start first, goal last, in map units = the paper's pixels, x east, y north), and optionally
``goal_radius`` and ``extra_walls`` (``[[x0, y0], [x1, y1]]`` segments for rooms or obstacles).
The walls are the centre line offset by half the width on each side (mitred at the corners) plus
a cap at each end, half a width beyond the start and the goal, so the start and the goal sit in
the middle of their end cells. Keeping the file to the centre line means a corridor can be
widened or re-routed by editing one number or one vertex, and the path length the paper reports
(187 px) is a property of the file, not of a drawing.

:func:`load_map` is the simulator's only I/O.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

MAPS_DIR = Path(__file__).with_name("maps")
DEFAULT_MAP = "hallway"


@dataclass(frozen=True)
class HallwayMap:
    """A parsed map. ``path`` is ``(N, 2)``, ``walls`` ``(M, 2, 2)``; both read-only."""

    name: str
    corridor_width: float
    path: np.ndarray
    walls: np.ndarray
    goal_radius: float
    description: str = ""

    @property
    def start(self) -> np.ndarray:
        return self.path[0]

    @property
    def goal(self) -> np.ndarray:
        return self.path[-1]

    @property
    def path_length(self) -> float:
        """Length of the centre line from start to goal (the paper's 187 px)."""
        return float(np.linalg.norm(np.diff(self.path, axis=0), axis=1).sum())

    @property
    def corners(self) -> np.ndarray:
        """The centre line's interior vertices where it changes direction: ``(K, 2)``."""
        d = np.diff(self.path, axis=0)
        cross = d[:-1, 0] * d[1:, 1] - d[:-1, 1] * d[1:, 0]
        return self.path[1:-1][np.abs(cross) > 1e-9]

    @property
    def start_heading_deg(self) -> float:
        """Heading of the first corridor: the direction the robot faces at the start."""
        d = self.path[1] - self.path[0]
        return float(np.degrees(np.arctan2(d[0], d[1])) % 360.0)

    def outline(self) -> np.ndarray:
        """The corridor's boundary polygon (without extra walls): ``(P, 2)``, closed implicitly."""
        left, right = _offset_polylines(self.path, self.corridor_width / 2.0)
        return np.concatenate([left, right[::-1]])

    def contains(self, point: np.ndarray) -> bool:
        """Whether a point lies inside the corridor outline (even-odd rule)."""
        poly = self.outline()
        x, y = float(point[0]), float(point[1])
        inside = False
        for (x0, y0), (x1, y1) in zip(poly, np.roll(poly, -1, axis=0), strict=True):
            if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
                inside = not inside
        return inside

    def progress(self, point: np.ndarray) -> tuple[int, float]:
        """The centre-line segment nearest to ``point`` and the distance left to its end vertex.

        The virtual operator uses this the way a person watching the map knows which corridor
        the robot is in and how far the next corner is.
        """
        a, b = self.path[:-1], self.path[1:]
        ab = b - a
        length = np.linalg.norm(ab, axis=1)
        u = np.clip(np.einsum("ij,ij->i", point - a, ab) / length**2, 0.0, 1.0)
        foot = a + u[:, None] * ab
        dist = np.linalg.norm(foot - point, axis=1)
        index = int(np.argmin(dist + 1e-9 * np.arange(len(dist))[::-1]))
        return index, float((1.0 - u[index]) * length[index])

    def point_ahead(self, point: np.ndarray, distance: float) -> np.ndarray:
        """The centre-line point ``distance`` further along the path than ``point``'s projection.

        A person getting a stuck robot going again points at the corridor a little ahead, not
        at a far corner the robot is pressed against the wall beside.
        """
        segment, remaining = self.progress(point)
        left = distance
        if left <= remaining:
            a, b = self.path[segment], self.path[segment + 1]
            return b - (b - a) / np.linalg.norm(b - a) * (remaining - left)
        left -= remaining
        for i in range(segment + 1, len(self.path) - 1):
            a, b = self.path[i], self.path[i + 1]
            length = float(np.linalg.norm(b - a))
            if left <= length:
                return a + (b - a) / length * left
            left -= length
        return self.path[-1].copy()

    def to_json(self) -> dict[str, Any]:
        """A JSON-able description for views (the server's map drawing)."""
        return {
            "name": self.name,
            "description": self.description,
            "corridor_width": self.corridor_width,
            "goal_radius": self.goal_radius,
            "path": self.path.tolist(),
            "walls": self.walls.tolist(),
            "start": self.start.tolist(),
            "goal": self.goal.tolist(),
            "path_length": self.path_length,
            "corners": len(self.corners),
        }


def _offset_polylines(path: np.ndarray, half: float) -> tuple[np.ndarray, np.ndarray]:
    """The left and right walls of a corridor around ``path``, end caps pushed out by ``half``."""
    d = np.diff(path, axis=0)
    u = d / np.linalg.norm(d, axis=1)[:, None]
    n = np.stack([-u[:, 1], u[:, 0]], axis=1)  # left normal
    sides = []
    for sign in (1.0, -1.0):
        points = [path[0] - u[0] * half + sign * n[0] * half]
        for i in range(1, len(path) - 1):
            miter = n[i - 1] + n[i]
            points.append(path[i] + sign * miter * half / (1.0 + n[i - 1] @ n[i]))
        points.append(path[-1] + u[-1] * half + sign * n[-1] * half)
        sides.append(np.array(points))
    return sides[0], sides[1]


def corridor_walls(path: np.ndarray, width: float) -> np.ndarray:
    """Wall segments ``(M, 2, 2)`` of a corridor of ``width`` around the centre line ``path``."""
    left, right = _offset_polylines(path, width / 2.0)
    segments = [np.stack([left[:-1], left[1:]], axis=1), np.stack([right[:-1], right[1:]], axis=1)]
    caps = np.array([[left[0], right[0]], [left[-1], right[-1]]])
    return np.concatenate([*segments, caps])


def parse_map(data: dict[str, Any]) -> HallwayMap:
    """Validates a map's JSON data; raises ValueError saying which field is wrong."""
    try:
        name = str(data.get("name", "map"))
        width = float(data["corridor_width"])
        path = np.asarray(data["path"], dtype=float)
    except (KeyError, TypeError, ValueError) as exc:
        raise ValueError(f"map needs a numeric corridor_width and a path: {exc}") from exc
    if not np.isfinite(width) or width <= 0:
        raise ValueError(f"map {name!r}: corridor_width must be a positive number, got {width}")
    if path.ndim != 2 or path.shape[1] != 2 or len(path) < 2 or not np.isfinite(path).all():
        raise ValueError(f"map {name!r}: path must be a list of at least two [x, y] points")
    if (np.linalg.norm(np.diff(path, axis=0), axis=1) <= 0).any():
        raise ValueError(f"map {name!r}: path has repeated consecutive points")
    walls = corridor_walls(path, width)
    extra = data.get("extra_walls", [])
    if extra:
        extra_arr = np.asarray(extra, dtype=float)
        if extra_arr.ndim != 3 or extra_arr.shape[1:] != (2, 2):
            raise ValueError(f"map {name!r}: extra_walls must be [[x0, y0], [x1, y1]] segments")
        walls = np.concatenate([walls, extra_arr])
    goal_radius = float(data.get("goal_radius", width / 2.0))
    if not goal_radius > 0:
        raise ValueError(f"map {name!r}: goal_radius must be positive")
    path.setflags(write=False)
    walls.setflags(write=False)
    return HallwayMap(
        name=name,
        corridor_width=width,
        path=path,
        walls=walls,
        goal_radius=goal_radius,
        description=str(data.get("description", "")),
    )


def load_map(source: str | Path = DEFAULT_MAP) -> HallwayMap:
    """Reads a map by bundled name (``hallway``) or file path: the simulator's one file read."""
    path = Path(source)
    if not path.suffix and not path.exists():
        path = MAPS_DIR / f"{source}.json"
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError as exc:
        raise ValueError(f"map file not found: {path}") from exc
    except json.JSONDecodeError as exc:
        raise ValueError(f"map file {path} is not valid JSON: {exc}") from exc
    if not isinstance(data, dict):
        raise ValueError(f"map file {path} must hold a JSON object")
    try:
        return parse_map(data)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from exc
