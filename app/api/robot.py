"""``/api/robot``: the simulated robot's state, reset and pause (404 ``no_robot`` without one)."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Query

from app.api.deps import RobotDep, RuntimeDep
from app.api.models import RobotOut
from app.robot_sim.state import RobotState

router = APIRouter(tags=["robot"])


@router.get("/api/robot", response_model=RobotOut)
def robot(runtime: RuntimeDep, link: RobotDep) -> RobotOut:
    """The robot: pose, command, controller state, trail, wall hits, the run's metrics."""
    snap = runtime.snapshot
    state = snap.robot if snap.robot is not None else link.state()
    return RobotOut.of(state, link.map_json)


@router.post("/api/robot/reset", response_model=RobotState)
def robot_reset(runtime: RuntimeDep, link: RobotDep) -> RobotState:
    """Back to the start with fresh metrics."""
    return runtime.reset_robot() or link.state()


@router.post("/api/robot/pause")
def robot_pause(runtime: RuntimeDep, _link: RobotDep, paused: bool = Query(True)) -> dict[str, Any]:
    """Pauses (``?paused=true``) or resumes (``false``) the robot; gestures still count."""
    runtime.set_robot_paused(paused)
    return {"paused": paused}
