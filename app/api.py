"""The REST and WebSocket API: FastAPI over the :class:`~app.runtime.Runtime`, OpenAPI at /docs.

Every handler is a thin view: it reads the runtime's latest snapshot, its event bus or its config,
or hands validated input to it. Input is parsed here, not by FastAPI's body binding, so that every
kind of bad input (too large, malformed JSON, NaN, a wrong field) gets one error shape that says
what and where, and is counted in ``/api/health``::

    422 {"detail": {"error": "frame_format", "where": "frame: bodies[0]",
                    "message": "frame: bodies[0]: joint 'Head' has a non-finite coordinate ..."}}
"""

from __future__ import annotations

import asyncio
import contextlib
import dataclasses
import json
import math
import time
from pathlib import Path
from typing import Any, Literal

from fastapi import FastAPI, HTTPException, Query, Request, WebSocket, WebSocketDisconnect
from fastapi.responses import FileResponse, JSONResponse
from fastapi.staticfiles import StaticFiles
from fastapi_offline import FastAPIOffline
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from app.config import PointbotConfig
from app.frame_format import (
    MAX_LINE_BYTES,
    FrameFormatError,
    Header,
    decode_json,
    is_header,
    parse_header,
)
from app.ingest_link import IngestError, submit_obj, supports_ingest
from app.pipeline.recognizer import BodyView
from app.pipeline.skeleton import JOINT_NAMES
from app.runtime import EVENT_HISTORY, Runtime

#: The largest request body ``POST /api/frames`` accepts (a batch of frames as a JSON array or
#: JSON Lines); one frame is at most ``MAX_LINE_BYTES``.
MAX_BODY_BYTES = 4 * 1024 * 1024
MAX_CONFIG_BYTES = 64 * 1024
#: Events a slow WebSocket client may fall behind before events to it are dropped (and counted).
WS_QUEUE = 1000

STATIC_DIR = Path(__file__).resolve().parent.parent / "static"


# --------------------------------------------------------------------------------------------
# Response models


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


class RobotPoseOut(BaseModel):
    x: float = Field(description="Map px, east.")
    y: float = Field(description="Map px, north.")
    heading_deg: float = Field(description="Clockwise from north.")
    speed: float = Field(description="px/s")
    radius: float


class RobotOut(BaseModel):
    """The simulated robot (issue 4's ``Simulation.state()``; further fields pass through)."""

    model_config = ConfigDict(extra="allow")

    t: float = Field(description="Simulated seconds since the run started.")
    map: str
    controller: str
    robot: RobotPoseOut
    command: dict[str, float] | None = Field(description="The heading and speed it follows.")
    controller_state: dict[str, Any]
    wall_hits: list[dict[str, Any]] = Field(description="The latest wall contacts.")
    goal_reached: bool
    metrics: dict[str, Any] = Field(description="The paper's Table 3 columns and more.")
    paused: bool = False
    trail: list[list[float]] = Field(default_factory=list, description="Map px points.")
    map_info: dict[str, Any] | None = Field(
        None, description="The hallway: walls, path, start, goal, corners, path length."
    )


class StateOut(BaseModel):
    t: float | None
    frame: int
    operator_id: str | None
    gesture: GestureOut | None
    bodies: list[BodyOut]
    robot: RobotOut | None


class EventsOut(BaseModel):
    events: list[dict[str, Any]]
    last_id: int = Field(description="The newest event id; pass it as ?since= to page on.")
    oldest_id: int | None = Field(description="The oldest id still in the bounded history.")


class IngestOut(BaseModel):
    accepted: int
    t: float | None = Field(description="The last accepted frame's t.")


class RecordingOut(BaseModel):
    recording: bool
    path: str | None
    frames: int


class RecordingFileOut(BaseModel):
    name: str
    bytes: int
    modified: float


class InfoOut(BaseModel):
    name: str = "pointbot"
    api_url: str | None
    viser_url: str | None
    source: str


# --------------------------------------------------------------------------------------------
# Helpers


def _body_out(view: BodyView) -> BodyOut:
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
        gesture=GestureOut(**view.gesture) if view.gesture else None,
        joints=joints,
        tracking={n: int(s) for n, s in zip(JOINT_NAMES, view.tracking.tolist(), strict=True)},
    )


def _reject(runtime: Runtime, status: int, kind: str, message: str, **extra: Any) -> HTTPException:
    runtime.input_errors.count(kind, message)
    return HTTPException(status, detail={"error": kind, "message": message, **extra})


def _strict_json(text: bytes, where: str) -> Any:
    """JSON without NaN/Infinity (which Python's json accepts but JSON does not)."""

    def no_constant(name: str) -> Any:
        raise ValueError(f"{name} is not valid JSON (numbers must be finite)")

    try:
        return json.loads(text, parse_constant=no_constant)
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise ValueError(f"{where}: malformed JSON: {error}") from None
    except ValueError as error:
        raise ValueError(f"{where}: {error}") from None


async def _read_limited(request: Request, limit: int, runtime: Runtime) -> bytes:
    """The request body, refusing (413) before reading more than ``limit`` bytes."""
    declared = request.headers.get("content-length")
    if declared is not None and declared.isdigit() and int(declared) > limit:
        raise _reject(
            runtime, 413, "too_large", f"body: {declared} bytes, over the limit of {limit}"
        )
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > limit:
            raise _reject(runtime, 413, "too_large", f"body: over the limit of {limit} bytes")
        chunks.append(chunk)
    return b"".join(chunks)


Item = tuple[str, Any]
"""(where, decoded object), or (where, FrameFormatError) for a line that did not decode."""


def _frame_items(body: bytes, content_type: str) -> list[Item]:
    """One frame object, a JSON array of them, or JSON Lines (each line judged on its own).

    Raises FrameFormatError only when the body as a whole cannot be read (empty, or a JSON
    document that does not parse).
    """
    text = body.strip()
    if not text:
        raise FrameFormatError("body", "empty body: send a frame object, an array or JSON Lines")
    ndjson = "ndjson" in content_type or "jsonl" in content_type
    if not ndjson and text[:1] in (b"{", b"["):
        obj = decode_json(text, "body") if len(text) <= MAX_LINE_BYTES else None
        if obj is None:  # a large batch: the per-line limit does not apply to the whole array
            try:
                obj = json.loads(text)
            except (json.JSONDecodeError, UnicodeDecodeError) as error:
                raise FrameFormatError("body", f"malformed JSON: {error}") from None
        if isinstance(obj, list):
            return [(f"frames[{i}]", item) for i, item in enumerate(obj)]
        return [("frame", obj)]
    items: list[Item] = []
    for i, line in enumerate(text.split(b"\n"), 1):
        if line.strip():
            try:
                items.append((f"line {i}", decode_json(line, f"line {i}")))
            except FrameFormatError as error:
                items.append((f"line {i}", error))
    return items


#: At most this many error messages are returned for one batch (all are counted).
MAX_REPORTED_ERRORS = 10


def _ingest(runtime: Runtime, items: list[Item]) -> dict[str, Any]:
    """Submits every frame on its own: good ones are queued, bad ones counted and reported.

    A first item that is a header (``{"format": "pointbot-frames", ...}``) applies to the rest,
    as in a file.
    """
    header = Header()
    accepted = rejected = 0
    last_t = None
    errors: list[FrameFormatError] = []
    for n, (where, obj) in enumerate(items):
        try:
            if isinstance(obj, FrameFormatError):
                raise obj
            if n == 0 and is_header(obj):
                header = parse_header(obj, where)
                continue
            last_t = submit_obj(runtime.source, obj, where, header)
            accepted += 1
        except IngestError as error:
            rejected += 1
            runtime.input_errors.count("frame_format", str(error))
            if len(errors) < MAX_REPORTED_ERRORS:
                errors.append(error)
    outcome: dict[str, Any] = {"accepted": accepted, "rejected": rejected, "t": last_t}
    if errors:
        outcome.update(
            error="frame_format",
            message=str(errors[0]),
            where=errors[0].where,
            errors=[str(e) for e in errors],
        )
    return outcome


# --------------------------------------------------------------------------------------------
# The app factory


def create_api(runtime: Runtime, static_dir: Path | None = STATIC_DIR) -> FastAPI:
    """The FastAPI app over ``runtime``; ``app.state.viser_url`` is set by the server."""
    # FastAPIOffline serves Swagger UI's assets itself: FastAPI's default loads them from a
    # CDN, which leaves /docs blank on a robot or lab network without internet access.
    api = FastAPIOffline(
        title="pointbot",
        version="0.1.0",
        description="Steer a robot by pointing: live state, gesture events, config and frame "
        "ingest. The 3D view is the viser server (see `GET /api/info`).",
    )
    api.state.runtime = runtime
    api.state.viser_url = None
    api.state.api_url = None
    api.state.ws_dropped = 0
    api.state.ws_replies_dropped = 0
    api.state.scene_stats = None
    api.state.ws_closers = set()
    api.state.ws_ingest = set()

    # ---- status ------------------------------------------------------------------------------

    @api.get("/api/health", response_model=HealthOut, tags=["status"])
    def health() -> HealthOut:
        """Liveness, rates, and every counter of rejected input and loop errors."""
        stats = runtime.stats
        try:
            source_status = runtime.source.status()
        except Exception as error:  # a status failure is itself worth reporting
            source_status = {"error": str(error)}
        if isinstance(source_status, BaseModel):
            source_status = source_status.model_dump()
        elif dataclasses.is_dataclass(source_status) and not isinstance(source_status, type):
            source_status = dataclasses.asdict(source_status)
        scene_stats = api.state.scene_stats() if callable(api.state.scene_stats) else None
        degraded = not runtime.running or (
            isinstance(source_status, dict)
            and source_status.get("last_error") is not None
            and not source_status.get("connected", True)
        )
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
            ws_dropped=api.state.ws_dropped,
            ws_replies_dropped=api.state.ws_replies_dropped,
            scene=scene_stats,
            viser_url=api.state.viser_url,
        )

    @api.get("/api/info", response_model=InfoOut, tags=["status"])
    def info() -> InfoOut:
        """Where the viser 3D view runs (its real port) and which source feeds the pipeline."""
        return InfoOut(
            api_url=api.state.api_url, viser_url=api.state.viser_url, source=runtime.source_name
        )

    @api.get("/api/state", response_model=StateOut, tags=["status"])
    def state() -> StateOut:
        """The latest frame: bodies (filtered joints, phase, verdicts), operator, gesture, robot."""
        snap = runtime.snapshot
        rec = snap.recognizer
        return StateOut(
            t=snap.t,
            frame=runtime.stats.frames,
            operator_id=rec.operator_id,
            gesture=GestureOut(**rec.gesture) if rec.gesture else None,
            bodies=[_body_out(b) for b in rec.bodies],
            robot=snap.robot,
        )

    # ---- events ------------------------------------------------------------------------------

    @api.get("/api/events", response_model=EventsOut, tags=["events"])
    def events(
        since: int | None = Query(
            None,
            ge=0,
            description="Page forward: the events with id greater than this, oldest first. "
            "Without it, the newest `limit` events.",
        ),
        limit: int = Query(100, ge=1, le=EVENT_HISTORY, description="At most this many."),
    ) -> EventsOut:
        """The bounded event history (oldest first in the list); ids increase by one per event.

        Without ``since`` it is the newest ``limit`` events, what a client joining late wants;
        ``limit`` reaches the whole history, and ``since`` pages through it from any id.
        """
        found = runtime.bus.latest(limit) if since is None else runtime.bus.since(since, limit)
        return EventsOut(
            events=found,
            last_id=runtime.bus.last_id,
            oldest_id=runtime.bus.oldest_id,
        )

    @api.websocket("/ws/events")
    async def ws_events(socket: WebSocket, since: int | None = None) -> None:
        """Every event as one JSON text message as it happens; ``?since=ID`` replays first."""
        await socket.accept()
        loop = asyncio.get_running_loop()
        queue: asyncio.Queue[dict[str, Any]] = asyncio.Queue(WS_QUEUE)

        def push(record: dict[str, Any]) -> None:
            def put() -> None:
                try:
                    queue.put_nowait(record)
                except asyncio.QueueFull:
                    api.state.ws_dropped += 1

            with contextlib.suppress(RuntimeError):  # the loop closed under us: nothing to do
                loop.call_soon_threadsafe(put)

        unsubscribe = runtime.bus.subscribe(push)
        closers = api.state.ws_closers
        closer = (loop, queue)
        closers.add(closer)

        async def watch() -> None:
            # Clients only listen; reading is how a hang-up is noticed while no event comes.
            with contextlib.suppress(Exception):
                while (await socket.receive()).get("type") != "websocket.disconnect":
                    pass
            if not queue.full():  # (if it is, the next send fails and ends the handler)
                queue.put_nowait(_GONE)

        watcher = asyncio.create_task(watch())
        sent = 0
        try:
            if since is not None:
                for record in runtime.bus.since(since, 100_000):
                    await socket.send_text(json.dumps(record))
                    sent = record["id"]
            while True:
                record = await queue.get()
                if record is _GONE:
                    break
                if record is _SHUTDOWN:
                    await socket.close(1001)
                    break
                if record["id"] <= sent:
                    continue
                await socket.send_text(json.dumps(record))
                sent = record["id"]
        except Exception:  # the client went away mid-send: nothing left to do for it
            pass
        finally:
            watcher.cancel()
            unsubscribe()
            closers.discard(closer)

    # ---- config ------------------------------------------------------------------------------

    @api.get("/api/config", response_model=PointbotConfig, tags=["config"])
    def get_config() -> PointbotConfig:
        """The one config model every slider and flag reads and writes."""
        return runtime.config

    @api.patch(
        "/api/config",
        response_model=PointbotConfig,
        tags=["config"],
        openapi_extra={
            "requestBody": {
                "required": True,
                "content": {
                    "application/json": {
                        "schema": {"type": "object"},
                        "example": {"detection": {"hold_s": 0.5}, "speed": {"v_max": 5.0}},
                    }
                },
                "description": 'A nested partial config; `{"preset": "paper"}` applies a '
                "preset. Every open GUI follows the change.",
            }
        },
    )
    async def patch_config(request: Request) -> PointbotConfig:
        """Validates and applies a partial config; 422 names each wrong field."""
        body = await _read_limited(request, MAX_CONFIG_BYTES, runtime)
        try:
            patch = _strict_json(body, "body")
        except ValueError as error:
            raise _reject(runtime, 422, "json", str(error)) from None
        if not isinstance(patch, dict):
            raise _reject(runtime, 422, "config", "body: a config patch must be a JSON object")
        try:
            return runtime.patch_config(patch, origin="api")
        except ValidationError as error:
            problems = []
            for e in error.errors():
                field = _field_path(e["loc"])
                if any(p["field"] == field for p in problems):  # one per field (unions)
                    continue
                problems.append(
                    {
                        "field": field,
                        "message": e["msg"],
                        "input": e.get("input") if _jsonable(e.get("input")) else None,
                    }
                )
            message = "; ".join(f"{p['field']}: {p['message']}" for p in problems)
            raise _reject(runtime, 422, "config", message, errors=problems) from None

    # ---- ingest ------------------------------------------------------------------------------

    @api.post(
        "/api/frames",
        response_model=IngestOut,
        tags=["ingest"],
        openapi_extra={
            "requestBody": {
                "required": True,
                "content": {
                    "application/json": {
                        "schema": {"type": "object"},
                        "example": {
                            "t": 1.0,
                            "bodies": [{"id": "1", "joints": {"Head": [0.0, 0.7, 2.0]}}],
                        },
                    },
                    "application/x-ndjson": {"schema": {"type": "string"}},
                },
                "description": "One frame object, a JSON array of frames, or JSON Lines, in "
                "pointbot's frame format. Needs `--source ingest`.",
            }
        },
    )
    async def post_frames(request: Request) -> IngestOut:
        """Feeds frames to the ingest source; any bad frame makes it a 422.

        Each frame is judged on its own: the good ones of a batch are queued even when others
        are refused; the 422's detail says how many of each, and what and where for each bad
        one (the first ten).
        """
        if not supports_ingest(runtime.source):
            raise HTTPException(
                409,
                detail={
                    "error": "not_ingest",
                    "message": f"the source is {runtime.source_name!r}; "
                    "start with --source ingest to post frames",
                },
            )
        body = await _read_limited(request, MAX_BODY_BYTES, runtime)
        try:
            items = _frame_items(body, request.headers.get("content-type", ""))
        except FrameFormatError as error:
            raise _reject(runtime, 422, "frame_format", str(error), where=error.where) from None
        outcome = _ingest(runtime, items)
        if outcome["rejected"]:
            raise HTTPException(422, detail=outcome)
        return IngestOut(accepted=outcome["accepted"], t=outcome["t"])

    @api.websocket("/ws/frames")
    async def ws_frames(socket: WebSocket, ack: Literal["all", "errors", "none"] = "all") -> None:
        """Each text message is a frame (or JSON Lines); each gets a JSON reply.

        ``{"accepted": n, "t": ...}`` or ``{"error": "frame_format", "message": ..., "where":
        ...}``; a bad message never closes the socket. ``?ack=errors`` replies to bad messages
        only, ``?ack=none`` never: a producer that does not read replies should say so, or its
        unread replies hold up its close handshake. Replies go through a bounded queue, so such
        a producer is never slowed down; replies beyond it are dropped and counted
        (``ws_replies_dropped`` in /api/health).
        """
        await socket.accept()
        if not supports_ingest(runtime.source):
            await socket.send_text(
                json.dumps(
                    {"error": "not_ingest", "message": "start with --source ingest to send frames"}
                )
            )
            await socket.close(1008)
            return
        entry = (asyncio.get_running_loop(), socket)
        api.state.ws_ingest.add(entry)
        replies: asyncio.Queue[str] = asyncio.Queue(WS_QUEUE)

        async def write() -> None:
            with contextlib.suppress(Exception):  # the socket closed: nothing left to tell
                while True:
                    await socket.send_text(await replies.get())

        writer = asyncio.create_task(write())
        try:
            while True:
                message = await socket.receive()
                if message.get("type") == "websocket.disconnect":
                    break
                data = message.get("text")
                if data is None and message.get("bytes") is not None:
                    data = message["bytes"].decode("utf-8", "replace")
                if data is None:
                    continue
                outcome = _ingest_message(runtime, data)
                if ack == "none" or (ack == "errors" and "error" not in outcome):
                    continue
                try:
                    replies.put_nowait(json.dumps(outcome))
                except asyncio.QueueFull:
                    api.state.ws_replies_dropped += 1
        except (WebSocketDisconnect, RuntimeError):
            pass
        finally:
            writer.cancel()
            api.state.ws_ingest.discard(entry)

    # ---- robot -------------------------------------------------------------------------------

    @api.get("/api/robot", response_model=RobotOut, tags=["robot"])
    def robot() -> dict[str, Any]:
        """The robot: pose, command, controller state, trail, wall hits, the run's metrics."""
        if runtime.robot is None:
            raise HTTPException(404, detail={"error": "no_robot", "message": "no robot simulated"})
        snap = runtime.snapshot
        state = snap.robot if snap.robot is not None else runtime.robot.state()
        return {**state, "map_info": getattr(runtime.robot, "map_json", None)}

    @api.post("/api/robot/reset", response_model=RobotOut, tags=["robot"])
    def robot_reset() -> dict[str, Any]:
        """Back to the start with fresh metrics."""
        if runtime.robot is None:
            raise HTTPException(404, detail={"error": "no_robot", "message": "no robot simulated"})
        state = runtime.reset_robot()
        return state or {}

    @api.post("/api/robot/pause", tags=["robot"])
    def robot_pause(paused: bool = Query(True)) -> dict[str, Any]:
        """Pauses (``?paused=true``) or resumes (``false``) the robot; gestures still count."""
        if runtime.robot is None:
            raise HTTPException(404, detail={"error": "no_robot", "message": "no robot simulated"})
        runtime.set_robot_paused(paused)
        return {"paused": paused}

    # ---- recordings --------------------------------------------------------------------------

    @api.get("/api/recordings", response_model=list[RecordingFileOut], tags=["recordings"])
    def recordings() -> list[RecordingFileOut]:
        """Recorded JSONL files, newest first."""
        return [RecordingFileOut(**r) for r in runtime.recordings.list()]

    @api.get("/api/recordings/status", response_model=RecordingOut, tags=["recordings"])
    def recording_status() -> RecordingOut:
        return RecordingOut(**runtime.recordings.status())

    @api.post("/api/recordings/start", response_model=RecordingOut, tags=["recordings"])
    def recording_start(
        name: str | None = Query(None, description="File name stem; default: a timestamp."),
    ) -> RecordingOut:
        """Starts recording every frame the pipeline sees, in the frame format (JSON Lines)."""
        try:
            return RecordingOut(**runtime.recordings.start(name))
        except ValueError as error:
            raise _reject(runtime, 422, "recording", str(error)) from None

    @api.post("/api/recordings/stop", response_model=RecordingOut, tags=["recordings"])
    def recording_stop() -> RecordingOut:
        return RecordingOut(**runtime.recordings.stop())

    # ---- the landing page --------------------------------------------------------------------

    if static_dir is not None and static_dir.is_dir():
        api.mount("/static", StaticFiles(directory=static_dir), name="static")
        index = static_dir / "index.html"

        @api.get("/", include_in_schema=False)
        def landing() -> FileResponse:
            return FileResponse(index)

    else:

        @api.get("/", include_in_schema=False)
        def landing_missing() -> JSONResponse:
            return JSONResponse(
                {"message": "pointbot API; see /docs", "viser_url": api.state.viser_url}
            )

    return api


_SHUTDOWN: Any = {"id": -1, "type": "shutdown"}
_GONE: Any = {"id": -2, "type": "client_gone"}


def close_event_sockets(api: FastAPI) -> None:
    """Asks every ``/ws/events`` handler to close its socket (1001, going away), from any
    thread, so a shutdown does not wait for clients that would never hang up."""

    def put(queue: asyncio.Queue[Any]) -> None:
        if queue.full():
            queue.get_nowait()
        queue.put_nowait(_SHUTDOWN)

    for loop, queue in list(api.state.ws_closers):
        with contextlib.suppress(RuntimeError):
            loop.call_soon_threadsafe(put, queue)
    for loop, socket in list(api.state.ws_ingest):
        with contextlib.suppress(RuntimeError):
            asyncio.run_coroutine_threadsafe(_close_quietly(socket), loop)


async def _close_quietly(socket: WebSocket) -> None:
    with contextlib.suppress(Exception):
        await socket.close(1001)


def _ingest_message(runtime: Runtime, data: str) -> dict[str, Any]:
    """One WebSocket ingest message -> its reply (errors counted like REST ones)."""
    if len(data) > MAX_BODY_BYTES:
        message = f"message: {len(data)} bytes, over the limit of {MAX_BODY_BYTES}"
        runtime.input_errors.count("too_large", message)
        return {"error": "too_large", "message": message}
    try:
        items = _frame_items(data.encode("utf-8"), "")
    except FrameFormatError as error:
        runtime.input_errors.count("frame_format", str(error))
        return {"error": "frame_format", "message": str(error), "where": error.where}
    outcome = _ingest(runtime, items)
    if not outcome["rejected"]:
        return {"accepted": outcome["accepted"], "t": outcome["t"]}
    return outcome


def _field_path(loc: tuple[Any, ...]) -> str:
    """A dotted field name from a pydantic error location, without union-member tags."""
    parts = [str(p) for p in loc if not (isinstance(p, str) and ("[" in p or "(" in p))]
    return ".".join(parts) or "(root)"


def _jsonable(value: Any) -> bool:
    try:
        json.dumps(value, allow_nan=False)
    except (TypeError, ValueError):
        return False
    return True
