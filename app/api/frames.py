"""``/api/frames`` and ``/ws/frames``: frames pushed into the ingest source (``--source ingest``).

Each frame is judged on its own: the good ones of a batch are queued even when others are
refused, and every bad one is counted in ``/api/health`` with what and where::

    422 {"detail": {"error": "frame_format", "where": "frame: bodies[0]",
                    "message": "frame: bodies[0]: joint 'Head' has a non-finite coordinate ..."}}
"""

from __future__ import annotations

import asyncio
import contextlib
import itertools
from typing import Any, Literal

from fastapi import APIRouter, HTTPException, Query, Request, WebSocket, WebSocketDisconnect
from starlette.requests import HTTPConnection

from app.api.deps import RuntimeDep, read_limited, reject
from app.api.events import WS_QUEUE
from app.api.ingest_parsing import MAX_BODY_BYTES, Busy, ParseWorker, parse_and_ingest
from app.api.models import IngestOut
from app.device.frame_format import FrameFormatError
from app.device.ingest import Producer
from app.jsonio import dumps
from app.live.ingest import supports_ingest
from app.live.runtime import Runtime

__all__ = ["MAX_BODY_BYTES", "router"]

router = APIRouter(tags=["ingest"])


@router.post(
    "/api/frames",
    response_model=IngestOut,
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
async def post_frames(
    request: Request,
    runtime: RuntimeDep,
    producer: str | None = Query(
        None,
        description="This producer's name: its own time base, and its body ids become "
        "`NAME/ID` (also the `X-Pointbot-Producer` header). Unnamed posts share one time base.",
    ),
) -> IngestOut:
    """Feeds frames to the ingest source; any bad frame makes it a 422.

    Each frame is judged on its own: the good ones of a batch are queued even when others
    are refused; the 422's detail says how many of each, and what and where for each bad
    one (the first ten). Parsing runs off the event loop; 503 ``busy`` when too many bodies
    wait for it.
    """
    _require_ingest(runtime)
    name = producer or request.headers.get("x-pointbot-producer")
    try:
        who = Producer.named(name) if name else Producer()
    except FrameFormatError as error:
        raise reject(runtime, 422, "producer", str(error), where="producer") from None
    body = await read_limited(request, MAX_BODY_BYTES, runtime)
    content_type = request.headers.get("content-type", "")
    try:
        outcome = await _worker(request).run(
            lambda: parse_and_ingest(runtime, body, content_type, who)
        )
    except Busy as error:
        raise reject(runtime, 503, "busy", str(error)) from None
    if "status" in outcome:
        status = outcome.pop("status")
        raise HTTPException(status, detail=outcome)
    if outcome.get("rejected") or "error" in outcome:
        raise HTTPException(422, detail=outcome)
    return IngestOut(accepted=outcome["accepted"], t=outcome["t"])


@router.websocket("/ws/frames")
async def ws_frames(
    socket: WebSocket,
    runtime: RuntimeDep,
    ack: Literal["all", "errors", "none"] = "all",
    producer: str | None = None,
) -> None:
    """Each text message is a frame (or JSON Lines); each gets a JSON reply.

    ``{"accepted": n, "t": ...}`` or ``{"error": "frame_format", "message": ..., "where":
    ...}``; a bad message never closes the socket. ``?ack=errors`` replies to bad messages
    only, ``?ack=none`` never: a producer that does not read replies should say so, or its
    unread replies hold up its close handshake. Replies go through a bounded queue, so such
    a producer is never slowed down; replies beyond it are dropped and counted
    (``ws_replies_dropped`` in /api/health).

    Each connection is a producer with its own time base (its ``t`` must increase among its
    own frames); ``?producer=NAME`` also prefixes its body ids (``NAME/ID``) so that several
    trackers' bodies stay apart.
    """
    await socket.accept()
    if not supports_ingest(runtime.source):
        await socket.send_text(
            dumps({"error": "not_ingest", "message": "start with --source ingest to send frames"})
        )
        await socket.close(1008)
        return
    try:
        who = Producer.named(producer) if producer else Producer(key=f"~ws-{next(_WS_IDS)}")
    except FrameFormatError as error:
        runtime.input_errors.count("producer", str(error))
        await socket.send_text(dumps({"error": "producer", "message": str(error)}))
        await socket.close(1008)
        return
    entry = (asyncio.get_running_loop(), socket)
    socket.app.state.ws_ingest.add(entry)
    replies: asyncio.Queue[str] = asyncio.Queue(WS_QUEUE)
    worker = _worker(socket)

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
            raw = (
                data.encode("utf-8", "surrogatepass") if data is not None else message.get("bytes")
            )
            if raw is None:
                continue
            try:
                outcome = await worker.run(lambda raw=raw: _ingest_message(runtime, raw, who))
            except Busy as error:
                runtime.input_errors.count("busy", str(error))
                outcome = {"error": "busy", "message": str(error)}
            if ack == "none" or (ack == "errors" and "error" not in outcome):
                continue
            try:
                replies.put_nowait(dumps(outcome))
            except asyncio.QueueFull:
                socket.app.state.ws_replies_dropped += 1
    except (WebSocketDisconnect, RuntimeError):
        pass
    finally:
        writer.cancel()
        socket.app.state.ws_ingest.discard(entry)
        forget = getattr(runtime.source, "forget_producer", None)
        if callable(forget) and producer is None:
            forget(who)  # (a named producer keeps its clock until it idles out)


_WS_IDS = itertools.count(1)


def _require_ingest(runtime: Runtime) -> None:
    if not supports_ingest(runtime.source):
        raise HTTPException(
            409,
            detail={
                "error": "not_ingest",
                "message": f"the source is {runtime.source_name!r}; "
                "start with --source ingest to post frames",
            },
        )


def _worker(connection: HTTPConnection) -> ParseWorker:
    return connection.app.state.parse_worker


def _ingest_message(runtime: Runtime, data: bytes, producer: Producer) -> dict[str, Any]:
    """One WebSocket ingest message -> its reply (errors counted like REST ones)."""
    outcome = parse_and_ingest(runtime, data, "", producer)
    outcome.pop("status", None)
    if "error" not in outcome:
        return {"accepted": outcome["accepted"], "t": outcome["t"]}
    return outcome
