"""The API's response models: what OpenAPI at /docs documents for each route."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Literal

from pydantic import BaseModel, Field

from app.pipeline.recognizer import BodyView
from app.pipeline.skeleton import JOINT_NAMES
from app.robot_sim.state import RobotState


class InputErrorsOut(BaseModel):
    counts: dict[str, int] = Field(description="Rejected inputs by kind.")
    total: int
    last: str | None = Field(description="The last rejection's message.")


class HealthOut(BaseModel):
    status: Literal["ok", "degraded"] = Field(
        description="degraded: the pipeline stopped, or the source is disconnected with an error."
    )
    source: str
    source_status: Any = Field(description="What the source reports about itself.")
    running: bool
    uptime_s: float
    frames: int
    frame_rate_hz: float
    recognizer_ms: float = Field(description="Mean (EMA) recognizer time per frame.")
    recognizer_ms_max: float
    loop_errors: int
    last_loop_error: str | None
    stream_restarts: int
    input_errors: InputErrorsOut
    last_event_id: int
    event_subscribers: int
    ws_dropped: int = Field(description="Events dropped for WebSocket clients too slow to read.")
    ws_replies_dropped: int = Field(
        description="Ingest replies dropped for /ws/frames producers that do not read them."
    )
    scene: dict[str, Any] | None = Field(description="The viser scene's render counters.")
    viser_url: str | None
    zenoh: list[dict[str, Any]] = Field(
        default_factory=list,
        description="Each zenoh publisher: endpoint, keys, messages sent, errors.",
    )
    source_stalled: bool = Field(
        False,
        description="No frame came for source.stall_timeout_s: the gesture was ended and the "
        "robot stopped (the dead-man rule). Health is degraded until frames come again.",
    )
    silent_s: float | None = Field(None, description="Wall seconds since the last frame.")
    stalls: int = Field(0, description="Times the dead-man rule fired.")
    last_stall_s: float | None = Field(
        None, description="How long after its last frame the latest stall was acted on (s)."
    )
    ingest_pending: int = Field(0, description="Ingest bodies waiting for the parse worker.")
    ingest_busy: int = Field(0, description="Ingest bodies refused (503) as the worker was full.")
    access_refused: dict[str, int] = Field(
        default_factory=dict,
        description="Requests refused by the access rules, by kind (forbidden_host, "
        "forbidden_origin, unauthorized, unsupported_media_type).",
    )


class GestureOut(BaseModel):
    body_id: str | None = None
    arm: str
    direction: list[float]
    heading_deg: float
    compass: str
    speed: float
    detection_s: float | None = None


class BodyOut(BaseModel):
    id: str
    is_operator: bool
    rejected: str | None = Field(description="Why the skeleton is not a plausible person.")
    phase: str = Field(description="idle, holding or pointing")
    hold_progress: float
    stale: bool
    shoulder_y: dict[str, float]
    gesture: GestureOut | None
    joints: dict[str, list[float] | None] = Field(
        description="Filtered joints, Kinect v2 camera metres; null where not delivered."
    )
    tracking: dict[str, int]


@dataclass(frozen=True, slots=True, kw_only=True)
class RobotOut(RobotState):
    """The simulated robot's state, and the map it drives in."""

    map_info: dict[str, Any] | None = None
    """The hallway: walls, path, start, goal, corners, path length."""

    @classmethod
    def of(cls, state: RobotState, map_info: dict[str, Any] | None) -> RobotOut:
        fields = {f.name: getattr(state, f.name) for f in dataclasses.fields(state)}
        return cls(**fields, map_info=map_info)


class StateOut(BaseModel):
    t: float | None
    frame: int
    operator_id: str | None
    gesture: GestureOut | None
    bodies: list[BodyOut]
    robot: RobotOut | None


class EventsOut(BaseModel):
    events: list[dict[str, Any]] = Field(
        description="Events as JSON (see GET /api/schema/events), each with id and wall_time."
    )
    last_id: int = Field(description="The newest event id; pass it as ?since= to page on.")
    oldest_id: int | None = Field(description="The oldest id still in the bounded history.")


class IngestOut(BaseModel):
    accepted: int
    t: float | None = Field(description="The last accepted frame's t.")


class RecordingOut(BaseModel):
    recording: bool
    path: str | None
    frames: int
    error: Literal["recording_failed"] | None = Field(
        None, description="The last recording ended because a write failed (a full disk)."
    )
    message: str | None = Field(None, description="Why it failed; the file keeps what it has.")


class RecordingFileOut(BaseModel):
    name: str
    bytes: int
    modified: float


class InfoOut(BaseModel):
    name: str = "pointbot"
    api_url: str | None
    viser_url: str | None
    source: str


def body_out(view: BodyView) -> BodyOut:
    """One recognizer body view as the API shows it (absent joints as null)."""
    joints: dict[str, list[float] | None] = {}
    for name, row in zip(JOINT_NAMES, view.joints.tolist(), strict=True):
        joints[name] = row if all(math.isfinite(v) for v in row) else None
    return BodyOut(
        id=view.id,
        is_operator=view.is_operator,
        rejected=view.rejected,
        phase=view.phase,
        hold_progress=float(view.hold_progress),
        stale=view.stale,
        shoulder_y={k: float(v) for k, v in view.shoulder_y.items() if math.isfinite(v)},
        gesture=GestureOut(**view.gesture.to_json()) if view.gesture else None,
        joints=joints,
        tracking={n: int(s) for n, s in zip(JOINT_NAMES, view.tracking.tolist(), strict=True)},
    )
