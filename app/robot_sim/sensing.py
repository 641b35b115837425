"""What the feedback controller may know of the world: simulated range rays, nothing else.

The controller never sees the map. It gets a range sensor that answers "how far to the nearest
wall along this heading" (a laser scanner's beams) and "how far could my body drive along this
heading" (the same scan processed against the robot's footprint, which is what a real robot's
local planner computes from its scanner). From those it finds the corridors, their axes and
its own offset, so the same controller works on any map file.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.robot_sim.geometry import cast_rays, distances_to_walls, heading_vector, sweep_disk


@dataclass(frozen=True, slots=True)
class Opening:
    """A direction in which the scan sees free space: a corridor leaving the robot's spot."""

    heading_deg: float
    depth: float
    """The longest ray inside the opening (px, capped at the sensor's range)."""


class RangeSensor:
    """Range rays against a fixed set of walls, with a count of rays cast for the benchmarks."""

    def __init__(self, walls: np.ndarray, max_range: float) -> None:
        self._walls = walls
        self.max_range = float(max_range)
        self.rays_cast = 0

    def ranges(self, origin: np.ndarray, headings_deg: np.ndarray | list[float]) -> np.ndarray:
        """Distance to the nearest wall along each heading (capped at the range)."""
        headings = np.asarray(headings_deg, dtype=float)
        self.rays_cast += len(headings)
        return cast_rays(origin, headings, self._walls, self.max_range)

    def nearest(self, origin: np.ndarray) -> float:
        """Distance to the closest wall in any direction (a full scan's shortest beam)."""
        self.rays_cast += 1
        if self._walls.size == 0:
            return self.max_range
        return min(self.max_range, float(distances_to_walls(origin, self._walls).min()))

    def free_distance(self, origin: np.ndarray, heading_deg: float, radius: float) -> float:
        """How far a disk of ``radius`` at ``origin`` could drive along the heading (capped)."""
        self.rays_cast += 1
        motion = heading_vector(heading_deg) * self.max_range
        contact = sweep_disk(origin, motion, radius, self._walls)
        return self.max_range if contact is None else contact.fraction * self.max_range

    def openings(self, origin: np.ndarray, rays: int, open_beyond: float) -> list[Opening]:
        """The corridors leaving ``origin``: runs of adjacent rays longer than ``open_beyond``.

        Each run's heading is its rays' mean direction, which from a corridor's centre line is
        the corridor's axis; an off-centre robot sees a slightly skewed axis, which the
        controller's wall alignment corrects once it drives.
        """
        headings = np.arange(rays) * (360.0 / rays)
        dist = self.ranges(origin, headings)
        is_open = dist > open_beyond
        if is_open.all() or not is_open.any():
            return []
        # Rotate so the scan starts on a closed ray: then no run wraps around 360 degrees.
        first_closed = int(np.argmin(is_open))
        order = np.roll(np.arange(rays), -first_closed)
        result: list[Opening] = []
        run: list[int] = []
        for index in [*order.tolist(), int(order[0])]:
            if is_open[index]:
                run.append(index)
                continue
            if run:
                rad = np.radians(headings[run])
                mean = np.degrees(np.arctan2(np.sin(rad).sum(), np.cos(rad).sum())) % 360.0
                result.append(Opening(float(mean), float(dist[run].max())))
                run = []
        return result
