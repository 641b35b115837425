"""A synthetic site: people placed in the map frame, seen by several sensors from their poses.

Multi-sensor tests and the fan-out benchmark need the same person as each sensor would see it:
each person is built in the level frame with the synthetic body model (standing at a map
point, facing a heading, the right arm aimed at a map target), brought into the map frame and
from there into every sensor's camera space by that sensor's pose. Each sensor gives the people
its own body ids, as real sensors do.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from app.device.synthetic.body_model import (
    BODY_PRESETS,
    Placement,
    Pose,
    forward_kinematics,
    shoulder_position,
)
from app.pipeline.map_frame import LEVEL_ORIGIN_M, MAP_TO_LEVEL, SensorPose
from app.pipeline.skeleton import Body, Frame

MapPoint = tuple[float, float]


@dataclass(frozen=True, slots=True)
class SitePerson:
    """A person at a map point; ``target(t)`` is the floor point the right arm aims at, or None."""

    name: str
    east_m: float
    north_m: float
    facing_deg: float = 0.0
    target: Callable[[float], MapPoint | None] = lambda _t: None
    shape: str = "medium"

    def level_joints(self, t: float) -> np.ndarray:
        shape = BODY_PRESETS[self.shape]
        placement = Placement(
            x_m=self.east_m,
            z_m=-self.north_m,
            facing_deg=self.facing_deg,
            floor_y_m=-LEVEL_ORIGIN_M[2],
        )
        aim = self.target(t)
        right = None
        if aim is not None:
            shoulder = shoulder_position(shape, placement, "right")
            goal = np.array([aim[0], -LEVEL_ORIGIN_M[2], -aim[1]])
            d = goal - shoulder
            right = d / np.linalg.norm(d) * shape.arm_reach_m * 0.98
        return forward_kinematics(shape, placement, Pose(right_hand=right))


def level_to_map(points: np.ndarray) -> np.ndarray:
    return points @ MAP_TO_LEVEL + np.asarray(LEVEL_ORIGIN_M)


def sensor_view(
    pose: SensorPose, people: Sequence[SitePerson], t: float, ids: Sequence[str]
) -> Frame:
    """What one sensor sees at ``t``: every person in its camera space, under its own ids."""
    bodies = tuple(
        Body.from_arrays(body_id, pose.from_map(level_to_map(person.level_joints(t))))
        for person, body_id in zip(people, ids, strict=True)
    )
    return Frame(t, bodies)


def site_recordings(
    poses: Sequence[SensorPose],
    people: Sequence[SitePerson],
    seconds: float,
    fps: float = 30.0,
) -> dict[str, list[Frame]]:
    """Each sensor's frames over ``seconds``; sensor ``k`` numbers people from ``10 * k + 1``."""
    times = [i / fps for i in range(round(seconds * fps))]
    out: dict[str, list[Frame]] = {}
    for k, pose in enumerate(poses):
        ids = [str(10 * (k + 1) + i + 1) for i in range(len(people))]
        out[pose.sensor_id] = [sensor_view(pose, people, t, ids) for t in times]
    return out


def aim_after(start_s: float, target: MapPoint) -> Callable[[float], MapPoint | None]:
    """Arm down until ``start_s``, then aimed at ``target`` for good."""
    return lambda t: target if t >= start_s else None
