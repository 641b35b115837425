"""``/api/health``, ``/api/info``, ``/api/state``: how the server is doing and what it sees."""

from __future__ import annotations

import dataclasses
import time
from typing import Any

from fastapi import APIRouter, Request
from pydantic import BaseModel

from app.api.deps import RuntimeDep
from app.api.models import (
    GestureOut,
    HealthOut,
    InfoOut,
    InputErrorsOut,
    RobotOut,
    StateOut,
    body_out,
)

router = APIRouter(tags=["status"])


def _source_status(runtime: Any) -> Any:
    try:
        status = runtime.source.status()
    except Exception as error:  # a status failure is itself worth reporting
        return {"error": str(error)}
    if isinstance(status, BaseModel):
        return status.model_dump()
    if dataclasses.is_dataclass(status) and not isinstance(status, type):
        return dataclasses.asdict(status)
    return status


@router.get("/api/health", response_model=HealthOut)
async def health(request: Request, runtime: RuntimeDep) -> HealthOut:
    """Liveness, rates, and every counter of rejected input and loop errors.

    Runs on the event loop (it only reads counters): no thread hand-off, so it answers fast
    even while the ingest worker is busy.
    """
    state = request.app.state
    stats = runtime.stats
    source_status = _source_status(runtime)
    scene_stats = state.scene_stats() if state.scene_stats is not None else None
    stall = runtime.watchdog.state()
    degraded = (
        not runtime.running
        or stall.stalled
        or (
            isinstance(source_status, dict)
            and source_status.get("last_error") is not None
            and not source_status.get("connected", True)
        )
    )
    worker = getattr(state, "parse_worker", None)
    return HealthOut(
        status="degraded" if degraded else "ok",
        source=runtime.source_name,
        source_status=source_status,
        running=runtime.running,
        uptime_s=time.time() - stats.started_wall,
        frames=stats.frames,
        frame_rate_hz=stats.frame_rate_hz,
        recognizer_ms=stats.recognizer_ms,
        recognizer_ms_max=stats.recognizer_ms_max,
        loop_errors=stats.loop_errors,
        last_loop_error=stats.last_loop_error,
        stream_restarts=stats.restarts,
        input_errors=InputErrorsOut(**runtime.input_errors.as_dict()),
        last_event_id=runtime.bus.last_id,
        event_subscribers=runtime.bus.subscriber_count,
        ws_dropped=state.ws_dropped,
        ws_replies_dropped=state.ws_replies_dropped,
        scene=scene_stats,
        zenoh=[publisher.status() for publisher in state.publishers],
        viser_url=state.viser_url,
        source_stalled=stall.stalled,
        silent_s=stall.silent_s,
        stalls=stall.stalls,
        last_stall_s=stall.last_stall_s,
        ingest_pending=worker.pending if worker is not None else 0,
        ingest_busy=worker.refused if worker is not None else 0,
        access_refused=dict(getattr(state, "access_refused", {})),
    )


@router.get("/api/info", response_model=InfoOut)
def info(request: Request, runtime: RuntimeDep) -> InfoOut:
    """Where the viser 3D view runs (its real port) and which source feeds the pipeline."""
    state = request.app.state
    return InfoOut(api_url=state.api_url, viser_url=state.viser_url, source=runtime.source_name)


@router.get("/api/state", response_model=StateOut)
def state(runtime: RuntimeDep) -> StateOut:
    """The latest frame: bodies (filtered joints, phase, verdicts), operator, gesture, robot."""
    snap = runtime.snapshot
    rec = snap.recognizer
    return StateOut(
        t=snap.t,
        frame=runtime.stats.frames,
        operator_id=rec.operator_id,
        gesture=GestureOut(**rec.gesture.to_json()) if rec.gesture else None,
        bodies=[body_out(b) for b in rec.bodies],
        robot=RobotOut.of(snap.robot, None) if snap.robot is not None else None,
    )
