"""How the robot turns pointing commands into motion: the paper's open loop, and feedback.

A controller gets the operator's latest :class:`Command` (pointed heading and speed, or None when
there is no live operator) and, each step, says which heading and speed to drive. It never
moves the robot itself; the :mod:`~app.robot_sim.kinematics` do, so both controllers obey the
same physics and wall contacts.

``open-loop`` is the paper: hold the last pointed heading and speed. Every degree of pointing
error becomes lateral drift (about 0.3 px per 5 px driven at 3.6°), so in a narrow corridor the
robot reaches a wall and someone has to point again.

``feedback`` is what the paper says is missing. A pointing gesture only *chooses a corridor*:
the open direction (found by a range scan) nearest to the pointed heading. The robot then
follows that corridor's axis, steers toward its centre from the left/right ranges, slows when a
wall is close, never drives further than its footprint is free, and stops at the centre of the
next junction or corner. If the operator already pointed at the next corridor (a gesture made
ahead of the corner), it turns there without stopping; otherwise it waits to be told.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np

from app.config import RobotConfig
from app.robot_sim.geometry import angle_diff, heading_vector, vector_heading
from app.robot_sim.kinematics import Pose, turn_toward
from app.robot_sim.sensing import Opening, RangeSensor
from app.robot_sim.state import ControllerState, RobotCommand

ControllerName = Literal["open-loop", "feedback"]
FeedbackMode = Literal["idle", "waiting", "turning", "driving"]

#: Distance (px) to a junction's centre that counts as having arrived.
ARRIVAL_EPS = 1e-6
#: A ray longer than this many corridor widths counts as open space.
OPEN_WIDTHS = 1.5
#: The side rays fan out this much (deg) either side of the perpendicular to fit the wall.
WALL_FAN_DEG = 20.0
#: Three hits within this many corridor widths of one line count as one straight wall.
COLLINEAR_WIDTHS = 0.01
#: A fitted wall further off the axis than this (deg) is not the corridor's wall.
MAX_AXIS_FIX_DEG = 25.0


@dataclass(frozen=True, slots=True)
class Command:
    """What the operator asked for: a map heading (deg, clockwise from north) and a speed (px/s)."""

    heading_deg: float
    speed: float


@dataclass(frozen=True, slots=True)
class Drive:
    """What a controller asks of the robot for one step."""

    heading_deg: float
    speed: float


class Controller(Protocol):
    """The interface the :class:`~app.robot_sim.simulation.Simulation` drives."""

    name: ControllerName

    def set_command(self, command: Command | None) -> None:
        """A new pointing command; None is the fail-safe (no operator: stop)."""
        ...

    def drive(self, pose: Pose, dt: float) -> Drive:
        """Heading and speed for the next ``dt`` seconds."""
        ...

    def reset(self) -> None:
        """Forgets everything, as at the start of a run."""
        ...

    def state(self) -> ControllerState:
        """A snapshot for views."""
        ...


class OpenLoopController:
    """The paper's robot: it holds the last pointed heading and speed until told otherwise."""

    name: ControllerName = "open-loop"

    def __init__(self, config: RobotConfig) -> None:
        self.config = config
        self._command: Command | None = None

    def set_command(self, command: Command | None) -> None:
        self._command = command

    def drive(self, pose: Pose, dt: float) -> Drive:
        if self._command is None:
            return Drive(pose.heading_deg, 0.0)
        return Drive(self._command.heading_deg, min(self._command.speed, self.config.max_speed))

    def reset(self) -> None:
        self._command = None

    def state(self) -> ControllerState:
        cmd = self._command
        return ControllerState(
            mode="idle" if cmd is None else "driving",
            command=command_view(cmd),
        )


class FeedbackController:
    """Corridor following with range rays: the pointing picks the corridor, the robot drives it.

    The controller keeps the corridor's axis and width, arms a side's junction detector once it
    has seen that side's wall (so the corridor it just left does not count as a junction), and
    marks a junction's centre half a corridor width past the point where a side opened.
    """

    name: ControllerName = "feedback"

    def __init__(self, config: RobotConfig, sensor: RangeSensor) -> None:
        self.config = config
        self.sensor = sensor
        self.reset()

    def reset(self) -> None:
        self._desired: Command | None = None
        self._needs_choice = False
        self._mode: FeedbackMode = "idle"
        self._axis: float | None = None
        self._width: float | None = None
        self._armed = {"left": False, "right": False}
        self._junction: np.ndarray | None = None
        self._last_openings: list[Opening] = []

    @property
    def mode(self) -> FeedbackMode:
        return self._mode

    @property
    def axis_deg(self) -> float | None:
        return self._axis

    def set_command(self, command: Command | None) -> None:
        self._desired = command
        if command is None:
            self._mode = "idle"
            self._needs_choice = False
        else:
            self._needs_choice = True

    def drive(self, pose: Pose, dt: float) -> Drive:
        if self._desired is None:
            self._mode = "idle"
            return Drive(pose.heading_deg, 0.0)
        position = pose.position
        if self._width is None:
            self._width = self._measure_width(position)
        if self._needs_choice:
            self._needs_choice = False
            self._choose(position)
        if self._mode in ("idle", "waiting") or self._axis is None:
            return Drive(pose.heading_deg, 0.0)
        if self._mode == "turning":
            if abs(angle_diff(pose.heading_deg, self._axis)) > self.config.align_deg:
                return Drive(self._axis, 0.0)
            self._start_leg()
        return self._follow(pose, dt)

    # -- decisions -------------------------------------------------------------------------

    def _measure_width(self, position: np.ndarray) -> float:
        """The narrowest through-line of the free space around the robot: the corridor width."""
        half = self.config.scan_rays // 2
        headings = np.arange(half) * (180.0 / half)
        forward = self.sensor.ranges(position, headings)
        backward = self.sensor.ranges(position, headings + 180.0)
        return float((forward + backward).min())

    def _nearest_opening(self, position: np.ndarray, heading_deg: float) -> Opening | None:
        assert self._width is not None
        self._last_openings = self.sensor.openings(
            position, self.config.scan_rays, OPEN_WIDTHS * self._width
        )
        best = min(
            self._last_openings,
            key=lambda o: abs(angle_diff(o.heading_deg, heading_deg)),
            default=None,
        )
        tolerance = self.config.corridor_tolerance_deg
        if best is None or abs(angle_diff(best.heading_deg, heading_deg)) > tolerance:
            return None
        return best

    def _choose(self, position: np.ndarray) -> None:
        """A new command: take the matching corridor now, or keep it for the next junction."""
        assert self._desired is not None
        best = self._nearest_opening(position, self._desired.heading_deg)
        if self._mode == "driving" and self._axis is not None:
            if best is None:
                return  # mid-corridor: the choice waits for the next junction
            off_axis = abs(angle_diff(best.heading_deg, self._axis))
            tolerance = self.config.corridor_tolerance_deg
            if off_axis <= tolerance:
                return  # straight on: keep the axis (and the new speed)
            if off_axis < 180.0 - tolerance:
                return  # a side corridor: turn at its centre, not here
            self._axis, self._mode = best.heading_deg, "turning"  # turn back
            return
        if best is None:
            self._mode = "waiting"
        else:
            self._axis, self._mode = best.heading_deg, "turning"

    def _start_leg(self) -> None:
        self._mode = "driving"
        self._armed = {"left": False, "right": False}
        self._junction = None

    def _at_junction(self, pose: Pose) -> Drive:
        """At a junction's or corner's centre: follow the pointed corridor, or wait for one."""
        assert self._desired is not None and self._axis is not None
        best = self._nearest_opening(pose.position, self._desired.heading_deg)
        if best is None:
            self._mode = "waiting"
            return Drive(pose.heading_deg, 0.0)
        if abs(angle_diff(best.heading_deg, self._axis)) <= self.config.corridor_tolerance_deg:
            self._junction = None  # straight on through the junction
            return Drive(self._axis, 0.0)
        self._axis, self._mode = best.heading_deg, "turning"
        return Drive(self._axis, 0.0)

    # -- corridor following ----------------------------------------------------------------

    def _wall_fit(
        self, position: np.ndarray, headings: np.ndarray, ranges: np.ndarray, open_beyond: float
    ) -> tuple[float, float] | None:
        """A straight side wall from three rays: (its heading along the axis, its distance).

        The three hit points must be collinear (a wall, not a corner or an opening); then the
        wall's direction corrects the axis and its perpendicular distance gives the offset,
        both exactly, even while the robot is still slightly skewed.
        """
        if (ranges > open_beyond).any():
            return None
        rad = np.radians(headings)
        hits = position + np.stack([np.sin(rad), np.cos(rad)], axis=1) * ranges[:, None]
        along = hits[2] - hits[0]
        length = float(np.hypot(*along))
        if length < 1e-9:
            return None
        along /= length
        normal = np.array([-along[1], along[0]])
        tolerance = COLLINEAR_WIDTHS * (self._width or 1.0)
        if abs(float((hits[1] - hits[0]) @ normal)) > tolerance:
            return None
        heading = vector_heading(along)
        assert self._axis is not None
        if abs(angle_diff(heading, self._axis)) > 90.0:
            heading = (heading + 180.0) % 360.0
        if abs(angle_diff(heading, self._axis)) > MAX_AXIS_FIX_DEG:
            return None
        return heading, abs(float((position - hits[0]) @ normal))

    def _follow(self, pose: Pose, dt: float) -> Drive:
        assert self._axis is not None and self._width is not None and self._desired is not None
        cfg = self.config
        position = pose.position
        fan = np.array([-WALL_FAN_DEG, 0.0, WALL_FAN_DEG])
        headings = np.concatenate([[self._axis], self._axis - 90.0 + fan, self._axis + 90.0 + fan])
        ranges = self.sensor.ranges(position, headings)
        open_beyond = OPEN_WIDTHS * self._width
        left_fit = self._wall_fit(position, headings[1:4], ranges[1:4], open_beyond)
        right_fit = self._wall_fit(position, headings[4:7], ranges[4:7], open_beyond)
        fits = [f for f in (left_fit, right_fit) if f is not None]
        front = float(ranges[0])
        if fits:  # align with the corridor's walls
            rad = np.radians([f[0] for f in fits])
            fitted = float(np.degrees(np.arctan2(np.sin(rad).sum(), np.cos(rad).sum())) % 360)
            if abs(angle_diff(fitted, self._axis)) > 1e-6:
                front = float(self.sensor.ranges(position, [fitted])[0])
            self._axis = fitted
        if left_fit is not None and right_fit is not None:
            self._width = left_fit[1] + right_fit[1]
        axis = self._axis
        closed = {"left": ranges[2] <= open_beyond, "right": ranges[5] <= open_beyond}
        for side, is_closed in closed.items():
            if is_closed:
                self._armed[side] = True
            elif self._armed[side]:
                self._armed[side] = False
                if self._junction is None:
                    self._junction = position + heading_vector(axis) * self._width / 2.0

        remaining = front - self._width / 2.0
        if self._junction is not None:
            remaining = min(remaining, float((self._junction - position) @ heading_vector(axis)))
        if remaining <= ARRIVAL_EPS:
            return self._at_junction(pose)

        # Offset right of the centre line (px): from both walls, or the one that is there.
        if left_fit is not None and right_fit is not None:
            offset = (left_fit[1] - right_fit[1]) / 2.0
        elif right_fit is not None:
            offset = self._width / 2.0 - right_fit[1]
        elif left_fit is not None:
            offset = left_fit[1] - self._width / 2.0
        else:
            offset = 0.0
        correction = math.degrees(math.atan(cfg.centering_gain * offset))
        correction = max(-cfg.max_correction_deg, min(cfg.max_correction_deg, correction))
        heading = (axis - correction) % 360.0

        speed = min(self._desired.speed, cfg.max_speed)
        speed = min(speed, math.sqrt(2.0 * cfg.decel * remaining))
        actual = turn_toward(pose.heading_deg, heading, cfg.turn_rate_deg_s * dt)
        along = math.cos(math.radians(angle_diff(actual, axis)))
        if along > 1e-3:
            speed = min(speed, remaining / (along * dt))
        side_walls = [f[1] for f in fits]
        if side_walls:
            clearance = min(side_walls) - cfg.radius
            if clearance < cfg.slow_clearance:
                speed *= max(0.25, clearance / cfg.slow_clearance)
        # The safety shield: never drive further than the footprint is free. Skipped when no
        # wall is within reach of this step at all (nearly always), which is exact too.
        if self.sensor.nearest(position) <= cfg.radius + speed * dt + cfg.min_gap:
            free = self.sensor.free_distance(position, actual, cfg.radius)
            speed = max(0.0, min(speed, (free - cfg.min_gap) / dt))
        return Drive(heading, speed)

    def state(self) -> ControllerState:
        cmd = self._desired
        junction = None
        if self._junction is not None:
            jx, jy = self._junction.tolist()
            junction = (jx, jy)
        return ControllerState(
            mode=self._mode,
            command=command_view(cmd),
            axis_deg=self._axis,
            corridor_width=self._width,
            junction=junction,
            openings=tuple(o.heading_deg for o in self._last_openings),
        )


def command_view(command: Command | None) -> RobotCommand | None:
    """A command as the robot state shows it."""
    if command is None:
        return None
    return RobotCommand(heading_deg=command.heading_deg, speed=command.speed)


def make_controller(name: ControllerName, config: RobotConfig, sensor: RangeSensor) -> Controller:
    """The controller called ``name`` (``open-loop`` or ``feedback``)."""
    if name == "open-loop":
        return OpenLoopController(config)
    if name == "feedback":
        return FeedbackController(config, sensor)
    raise ValueError(f"unknown controller {name!r}: use 'open-loop' or 'feedback'")
