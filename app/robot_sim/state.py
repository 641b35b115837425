"""The robot's state as one typed model: what the simulation reports, the API serves, the GUI draws.

:meth:`~app.robot_sim.simulation.Simulation.state` builds it; ``GET /api/robot`` serves it
(``to_json()``, the same fields the API has always sent), the 3D view and the status panel read
its attributes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from app.pipeline.events import WallHit, WireModel


@dataclass(frozen=True, slots=True, kw_only=True)
class RobotPose(WireModel):
    x: float
    """Map px, east."""
    y: float
    """Map px, north."""
    heading_deg: float
    """Clockwise from north."""
    speed: float
    """px/s"""
    radius: float


@dataclass(frozen=True, slots=True, kw_only=True)
class RobotCommand(WireModel):
    """The heading and speed the robot follows."""

    heading_deg: float
    speed: float


@dataclass(frozen=True, slots=True, kw_only=True)
class ControllerState(WireModel):
    """What the controller is doing; the corridor fields only for the feedback controller."""

    _omit_none: ClassVar[frozenset[str]] = frozenset(
        {"axis_deg", "corridor_width", "junction", "openings"}
    )

    mode: str
    """idle or driving (open-loop); following, waiting, turning ... (feedback)."""
    command: RobotCommand | None
    axis_deg: float | None = None
    corridor_width: float | None = None
    junction: tuple[float, float] | None = None
    openings: tuple[float, ...] | None = None


@dataclass(frozen=True, slots=True, kw_only=True)
class RunMetrics(WireModel):
    """The experiment's numbers so far (the paper's Table 3 columns and more)."""

    completion_time_s: float | None
    elapsed_s: float
    gestures: int
    wall_hits: int
    success: bool
    path_length: float
    avg_speed: float
    commands: int
    ignored_events: int


@dataclass(frozen=True, slots=True, kw_only=True)
class RobotState(WireModel):
    """One snapshot of the simulated robot."""

    _omit_none: ClassVar[frozenset[str]] = frozenset({"trail"})

    t: float
    """Simulated seconds since the run started."""
    map: str
    controller: str
    robot: RobotPose
    command: RobotCommand | None
    controller_state: ControllerState
    wall_hits: tuple[WallHit, ...]
    """The latest wall contacts (at most 50)."""
    goal_reached: bool
    awaiting_command: bool
    """No command, or waiting at a junction: the robot moves only after a gesture."""
    metrics: RunMetrics
    paused: bool = False
    trail: tuple[tuple[float, float], ...] | None = None
    """Map px points, oldest first (None: not asked for)."""


__all__ = ["ControllerState", "RobotCommand", "RobotPose", "RobotState", "RunMetrics"]
