"""The robot's motion: a disk that turns toward a heading and drives until it touches a wall.

The model is the paper's virtual robot made physical enough to test: it rotates toward the
commanded heading at a bounded rate, then moves along its new heading for the step. The move is
swept against every wall in closed form (:func:`~app.robot_sim.geometry.sweep_disk`), so the
robot stops exactly where it first touches, however long the step; it is left a hair
(:data:`CONTACT_BACKOFF`) short of the wall so rounding can never put it inside one.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from app.robot_sim.geometry import Contact, angle_diff, heading_vector, sweep_disk

#: How far (map px) the robot is left short of a wall it touched.
CONTACT_BACKOFF = 1e-9


@dataclass(frozen=True, slots=True)
class Pose:
    """Where the robot is (map px), where it faces (deg clockwise from north), how fast it goes."""

    x: float
    y: float
    heading_deg: float
    speed: float = 0.0

    @property
    def position(self) -> np.ndarray:
        return np.array([self.x, self.y])


@dataclass(frozen=True, slots=True)
class MoveResult:
    """A step's outcome: the new pose, the distance driven, and the wall contact if any."""

    pose: Pose
    distance: float
    contact: Contact | None


def turn_toward(current_deg: float, target_deg: float, max_step_deg: float) -> float:
    """The heading after rotating from ``current`` toward ``target`` by at most ``max_step``."""
    diff = angle_diff(target_deg, current_deg)
    if abs(diff) <= max_step_deg:
        return target_deg % 360.0
    return (current_deg + np.sign(diff) * max_step_deg) % 360.0


def move(
    pose: Pose,
    heading_deg: float,
    speed: float,
    dt: float,
    walls: np.ndarray,
    radius: float,
    turn_rate_deg_s: float,
    turn_in_place_deg: float = 0.0,
) -> MoveResult:
    """Advances the robot by ``dt`` toward ``heading_deg`` at ``speed``, stopping at a wall.

    While the heading is more than ``turn_in_place_deg`` off, the robot only rotates: a robot
    that drove its turning arc would sweep into the wall it just stopped at.
    """
    turn = abs(angle_diff(heading_deg, pose.heading_deg))
    heading = turn_toward(pose.heading_deg, heading_deg, turn_rate_deg_s * dt)
    speed = max(0.0, float(speed))
    drive_s = dt
    if abs(angle_diff(heading_deg, heading)) > turn_in_place_deg:
        speed = 0.0
    elif turn > turn_in_place_deg:
        # The turn in place ended during this step: drive only for the rest of it.
        drive_s = max(0.0, dt - (turn - turn_in_place_deg) / turn_rate_deg_s)
    motion = heading_vector(heading) * speed * drive_s
    start = pose.position
    contact = sweep_disk(start, motion, radius, walls)
    length = speed * drive_s
    if contact is None:
        end = start + motion
        return MoveResult(Pose(float(end[0]), float(end[1]), heading, speed), length, None)
    fraction = max(0.0, contact.fraction - CONTACT_BACKOFF / length) if length > 0 else 0.0
    end = start + motion * fraction
    stopped = replace(pose, x=float(end[0]), y=float(end[1]), heading_deg=heading, speed=0.0)
    return MoveResult(stopped, length * fraction, contact)
