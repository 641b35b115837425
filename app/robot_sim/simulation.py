"""One robot on one map, stepped by a simulated clock: the object the server and experiments drive.

Usage (the server's live loop, or :mod:`~app.robot_sim.experiment`)::

    sim = Simulation(load_map("hallway"), config.robot)   # a RobotConfig or a PointbotConfig
    sim.apply_events(recognizer.process(frame))            # pointing events -> commands
    notices = sim.step(dt)                                 # advance the clock by dt seconds
    snapshot = sim.state()                                 # RobotState: pose, trail, metrics
    sim.command(90.0, 2.5); sim.stop(); sim.reset()        # direct control, e.g. from REST
    sim.set_config(new_robot_config)                       # live slider changes

Event handling: ``pointing_started`` and ``pointing_updated`` become a :class:`Command` (their
``heading_deg`` and ``speed``; a ``pointing_started`` counts as one gesture);
``pointing_ended`` changes nothing (the robot keeps the last command, as in the paper);
``tracking_lost`` and ``operator_changed`` stop the robot (fail-safe: no live operator, no
motion: a new operator must point first). Unknown or malformed events are counted in
``metrics.ignored_events`` and otherwise ignored.

On wall contact the robot stops where it touched, the hit is recorded, and the command is
dropped, so each hit needs a new gesture (the paper's "help was offered whenever the robot hit
the wall"). A command that only presses the robot on against the wall it touched stops it
again without counting a new hit; the next hit counts once the robot has moved free
(:data:`REHIT_DISTANCE`). Reaching the goal ends the run: later steps do nothing.

``step`` returns notices (the typed events of :mod:`app.pipeline.events`) of what happened in
the step: ``WallHit`` (with the robot's centre and the touched point), ``GoalReached``,
``Waiting`` (the feedback controller stopped at a junction and wants a gesture). Events may come
typed or as their wire JSON (a mapping with ``type``), as a client would send them.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from app.config import PointbotConfig, RobotConfig
from app.pipeline.events import Event, GoalReached, Waiting, WallHit, WireModel
from app.robot_sim.controllers import (
    Command,
    Controller,
    ControllerName,
    command_view,
    make_controller,
)
from app.robot_sim.kinematics import Pose, move
from app.robot_sim.map import HallwayMap
from app.robot_sim.sensing import RangeSensor
from app.robot_sim.state import RobotPose, RobotState, RunMetrics

Notice = WallHit | GoalReached | Waiting
Incoming = Event | Mapping[str, Any]
"""A typed event, or its wire JSON."""

#: The trail records a point whenever the robot has moved this far (px) since the last one.
TRAIL_SPACING = 0.25
#: The trail keeps the latest this many points, so a live session's snapshots stay small.
TRAIL_MAX_POINTS = 4000
#: A contact counts as a new wall hit only after the robot has moved this far (px) in one step.
REHIT_DISTANCE = 0.05


class Simulation:
    """The hallway, the robot and its controller, advanced only by :meth:`step`."""

    def __init__(
        self,
        hallway: HallwayMap,
        config: RobotConfig | PointbotConfig | None = None,
        controller: ControllerName | None = None,
    ) -> None:
        self.map = hallway
        self._config = _robot_config(config)
        self._controller_name: ControllerName = controller or self._config.controller
        self.sensor = RangeSensor(hallway.walls, self._config.sensor_range)
        self.controller: Controller = make_controller(
            self._controller_name, self._config, self.sensor
        )
        self.reset()

    # -- control ---------------------------------------------------------------------------

    @property
    def config(self) -> RobotConfig:
        return self._config

    def set_config(self, config: RobotConfig | PointbotConfig) -> None:
        """Applies new tunables; ``config.controller`` now decides the controller (a different
        one than running restarts it, so the robot stops until the next command)."""
        new = _robot_config(config)
        switch = new.controller != self._controller_name
        self._config = new
        self.sensor.max_range = new.sensor_range
        if switch:
            self._controller_name = new.controller
            self.controller = make_controller(new.controller, new, self.sensor)
        else:
            self.controller.config = new  # type: ignore[attr-defined]

    def reset(self) -> None:
        """Back to the start, stopped, facing the first corridor, with fresh metrics."""
        start = self.map.start
        self.pose = Pose(float(start[0]), float(start[1]), self.map.start_heading_deg, 0.0)
        self.controller.reset()
        self.t = 0.0
        self.distance = 0.0
        self.wall_hits = 0
        self.gestures = 0
        self.commands = 0
        self.ignored_events = 0
        self.goal_reached = False
        self.completion_time: float | None = None
        self.hits: list[WallHit] = []
        self.trail: deque[tuple[float, float]] = deque(
            [(self.pose.x, self.pose.y)], maxlen=TRAIL_MAX_POINTS
        )
        self._command: Command | None = None
        self._in_contact = False

    def command(self, heading_deg: float, speed: float) -> None:
        """Steers directly (what a pointing event does): a map heading and a speed in px/s."""
        if not (math.isfinite(heading_deg) and math.isfinite(speed)) or speed < 0:
            raise ValueError(
                f"command needs a finite heading and speed >= 0: {heading_deg}, {speed}"
            )
        self._command = Command(float(heading_deg) % 360.0, float(speed))
        self.commands += 1
        self.controller.set_command(self._command)

    def stop(self) -> None:
        """The fail-safe: drop the command, so the robot stops until the next one."""
        self._command = None
        self.controller.set_command(None)

    def apply_event(self, event: Incoming) -> None:
        """Feeds one recognizer event (see the module docstring for what each type does)."""
        kind = event.get("type") if isinstance(event, (Mapping, WireModel)) else None
        if kind == "pointing_updated" and not self._config.follow_updates:
            return
        if kind in ("pointing_started", "pointing_updated"):
            try:
                heading, speed = float(event["heading_deg"]), float(event["speed"])
                self.command(heading, speed)
            except (KeyError, TypeError, ValueError):
                self.ignored_events += 1
                return
            if kind == "pointing_started":
                self.gestures += 1
        elif kind in ("tracking_lost", "operator_changed"):
            self.stop()
        elif kind != "pointing_ended":
            self.ignored_events += 1

    def apply_events(self, events: Sequence[Incoming]) -> None:
        for event in events:
            self.apply_event(event)

    # -- time ------------------------------------------------------------------------------

    @property
    def done(self) -> bool:
        return self.goal_reached

    def step(self, dt: float, events: Sequence[Incoming] | None = None) -> list[Notice]:
        """Applies ``events``, then advances the clock by ``dt`` seconds."""
        if not (math.isfinite(dt) and dt >= 0):
            raise ValueError(f"dt must be a finite number >= 0, got {dt}")
        if events:
            self.apply_events(events)
        if self.goal_reached or dt == 0.0:
            return []  # a zero step only applies the events
        self.t += dt
        notices: list[Notice] = []
        was_waiting = self.waiting
        drive = self.controller.drive(self.pose, dt)
        cfg = self._config
        result = move(
            self.pose,
            drive.heading_deg,
            drive.speed,
            dt,
            self.map.walls,
            cfg.radius,
            cfg.turn_rate_deg_s,
            cfg.turn_in_place_deg,
        )
        self.pose = result.pose
        self.distance += result.distance
        last = self.trail[-1]
        if math.hypot(self.pose.x - last[0], self.pose.y - last[1]) >= TRAIL_SPACING:
            self.trail.append((self.pose.x, self.pose.y))
        if result.distance > REHIT_DISTANCE:
            self._in_contact = False
        if result.contact is None:
            pass
        elif self._in_contact:
            self.stop()  # pressing on against the wall it touched: the same hit
        else:
            self._in_contact = True
            self.wall_hits += 1
            cx, cy = result.contact.center.tolist()
            px, py = result.contact.point.tolist()
            hit = WallHit(t=self.t, center=(cx, cy), point=(px, py))
            self.hits.append(hit)
            notices.append(hit)
            self.stop()
        if np.hypot(*(self.pose.position - self.map.goal)) <= self.map.goal_radius:
            self.goal_reached = True
            self.completion_time = self.t
            self.pose = Pose(self.pose.x, self.pose.y, self.pose.heading_deg, 0.0)
            notices.append(GoalReached(t=self.t))
        elif not was_waiting and self.waiting:
            notices.append(Waiting(t=self.t))
        return notices

    # -- views -----------------------------------------------------------------------------

    @property
    def waiting(self) -> bool:
        """The feedback controller stopped at a junction and wants a gesture."""
        return getattr(self.controller, "mode", None) == "waiting"

    @property
    def awaiting_command(self) -> bool:
        """The robot will not move until someone points: no command (start, after a wall hit,
        after losing the operator) or waiting at a junction."""
        return not self.goal_reached and (self._command is None or self.waiting)

    def metrics(self) -> RunMetrics:
        """The experiment's numbers so far (the paper's Table 3 columns and more)."""
        elapsed = self.completion_time if self.completion_time is not None else self.t
        return RunMetrics(
            completion_time_s=self.completion_time,
            elapsed_s=elapsed,
            gestures=self.gestures,
            wall_hits=self.wall_hits,
            success=self.goal_reached,
            path_length=self.distance,
            avg_speed=self.distance / elapsed if elapsed > 0 else 0.0,
            commands=self.commands,
            ignored_events=self.ignored_events,
        )

    def state(self, trail: bool = True, paused: bool = False) -> RobotState:
        """A snapshot for views; ``trail=False`` leaves out the (growing) trail."""
        cmd = self._command
        return RobotState(
            t=self.t,
            map=self.map.name,
            controller=self._controller_name,
            robot=RobotPose(
                x=self.pose.x,
                y=self.pose.y,
                heading_deg=self.pose.heading_deg,
                speed=self.pose.speed,
                radius=self._config.radius,
            ),
            command=command_view(cmd),
            controller_state=self.controller.state(),
            wall_hits=tuple(self.hits[-50:]),
            goal_reached=self.goal_reached,
            awaiting_command=self.awaiting_command,
            metrics=self.metrics(),
            paused=paused,
            trail=tuple(self.trail) if trail else None,
        )


def _robot_config(config: RobotConfig | PointbotConfig | None) -> RobotConfig:
    if config is None:
        return RobotConfig()
    if isinstance(config, PointbotConfig):
        return config.robot
    return config
