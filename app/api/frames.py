"""``/api/frames`` and ``/ws/frames``: frames pushed into the ingest source (``--source ingest``).

Each frame is judged on its own: the good ones of a batch are queued even when others are
refused, and every bad one is counted in ``/api/health`` with what and where::

    422 {"detail": {"error": "frame_format", "where": "frame: bodies[0]",
                    "message": "frame: bodies[0]: joint 'Head' has a non-finite coordinate ..."}}
"""

from __future__ import annotations

import asyncio
import contextlib
import json
from typing import Any, Literal

from fastapi import APIRouter, HTTPException, Request, WebSocket, WebSocketDisconnect

from app.api.deps import RuntimeDep, read_limited, reject
from app.api.events import WS_QUEUE
from app.api.models import IngestOut
from app.device.frame_format import (
    MAX_LINE_BYTES,
    FrameFormatError,
    Header,
    decode_json,
    is_header,
    parse_header,
)
from app.live.ingest import IngestError, submit_obj, supports_ingest
from app.live.runtime import Runtime

#: The largest request body ``POST /api/frames`` accepts (a batch of frames as a JSON array or
#: JSON Lines); one frame is at most ``MAX_LINE_BYTES``.
MAX_BODY_BYTES = 4 * 1024 * 1024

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
async def post_frames(request: Request, runtime: RuntimeDep) -> IngestOut:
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
    body = await read_limited(request, MAX_BODY_BYTES, runtime)
    try:
        items = _frame_items(body, request.headers.get("content-type", ""))
    except FrameFormatError as error:
        raise reject(runtime, 422, "frame_format", str(error), where=error.where) from None
    outcome = _ingest(runtime, items)
    if outcome["rejected"]:
        raise HTTPException(422, detail=outcome)
    return IngestOut(accepted=outcome["accepted"], t=outcome["t"])


@router.websocket("/ws/frames")
async def ws_frames(
    socket: WebSocket, runtime: RuntimeDep, ack: Literal["all", "errors", "none"] = "all"
) -> None:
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
    socket.app.state.ws_ingest.add(entry)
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
                socket.app.state.ws_replies_dropped += 1
    except (WebSocketDisconnect, RuntimeError):
        pass
    finally:
        writer.cancel()
        socket.app.state.ws_ingest.discard(entry)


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
