"""Adapts the :class:`~app.robot_sim.simulation.Simulation` to the runtime's ``RobotLink``.

The simulation is stepped by the frames' clock: each frame advances it by the time since the
previous frame (capped, so a paused stream or a replay jump does not teleport the robot), after
the recognizer's events of that frame were applied. Its notices (``wall_hit``, ``goal_reached``,
``waiting``) become events on the bus like the recognizer's.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

from app.config import PointbotConfig
from app.pipeline.events import Event, RobotReset
from app.pipeline.skeleton import Frame
from app.robot_sim.map import HallwayMap, load_map
from app.robot_sim.simulation import Simulation
from app.robot_sim.state import RobotState

#: The longest step one frame may advance the robot (s).
MAX_STEP_S = 0.2


class SimulationLink:
    """The robot as the pipeline loop drives it: events in, notices out, pause and reset."""

    def __init__(self, config: PointbotConfig, hallway: HallwayMap | None = None) -> None:
        self.map = hallway or load_map()
        self.sim = Simulation(self.map, config)
        self._last_t: float | None = None
        self._paused = False
        self._map_json = self.map.to_json()

    @property
    def map_json(self) -> dict[str, Any]:
        """The hallway for drawing: walls, path, start, goal, corners, path length."""
        return self._map_json

    @property
    def paused(self) -> bool:
        return self._paused

    @paused.setter
    def paused(self, value: bool) -> None:
        self._paused = bool(value)

    def set_config(self, config: PointbotConfig) -> None:
        self.sim.set_config(config)

    def handle(self, events: Sequence[Event], frame: Frame) -> list[Event]:
        dt = 0.0 if self._last_t is None else frame.t - self._last_t
        self._last_t = frame.t
        if not math.isfinite(dt) or dt < 0:
            dt = 0.0
        dt = min(dt, MAX_STEP_S)
        if self._paused or dt <= 0.0:
            # A zero step (the first frame) only applies the events: controllers divide by dt.
            self.sim.apply_events(events)
            return []
        notices = self.sim.step(dt, events)
        return [dataclasses.replace(n, t=frame.t, sim_t=n.t) for n in notices]

    def reset(self) -> list[Event]:
        self.sim.reset()
        return [RobotReset(t=self._last_t)]

    def state(self) -> RobotState:
        return self.sim.state(trail=True, paused=self._paused)
