"""What the runtime needs of its parts: the robot it steers and the sinks it feeds frames to."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

from app.config import PointbotConfig
from app.pipeline.events import Event
from app.pipeline.skeleton import Frame
from app.robot_sim.state import RobotState


class FrameSink(Protocol):
    """Gets every frame the loop processed (a recording); ``stop`` ends it after a failure."""

    def write(self, frame: Frame) -> None: ...

    def stop(self) -> Any: ...


class RobotLink(Protocol):
    """What the loop needs of the simulated robot (the simulation adapter is
    :class:`~app.live.robot_link.SimulationLink`)."""

    def handle(self, events: Sequence[Event], frame: Frame) -> list[Event]:
        """Takes the recognizer's events of one frame, advances to ``frame.t``; robot events."""
        ...

    def state(self) -> RobotState: ...

    @property
    def map_json(self) -> dict[str, Any] | None:
        """The map the robot drives in, for drawing (walls, path, start, goal)."""
        ...

    def reset(self) -> list[Event]: ...

    def set_config(self, config: PointbotConfig) -> None: ...

    @property
    def paused(self) -> bool: ...

    @paused.setter
    def paused(self, value: bool) -> None: ...
