"""Turning an ingest body into queued frames, off the event loop and within bounds.

Decoding and validating a few megabytes of frames takes Python hundreds of milliseconds. Done on
the event loop (as it once was) it froze every other request, health included, for that long.
:class:`ParseWorker` runs it in one worker thread instead, behind a bounded number of pending
jobs: when :data:`MAX_PENDING` bodies wait already, the next is refused at once (503 ``busy``)
rather than queued without end. The worker pauses briefly every :data:`YIELD_EVERY` frames, so
the event loop gets the GIL back within milliseconds.

Limits, the same for every encoding (one object, a JSON array, JSON Lines, a WebSocket message):
a body of at most ``MAX_BODY_BYTES``, at most :data:`MAX_BODY_FRAMES` frames, a line of at most
``MAX_LINE_BYTES``, nesting at most :data:`~app.device.json_limits.MAX_DEPTH` deep.
"""

from __future__ import annotations

import asyncio
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

from app.device.frame_format import (
    MAX_LINE_BYTES,
    FrameFormatError,
    Header,
    decode_json,
    is_header,
    parse_header,
)
from app.device.ingest import MAX_BODY_FRAMES, Producer
from app.live.ingest import IngestError, IngestTarget, submit_obj
from app.live.runtime import Runtime

#: The largest request body or WebSocket message (a batch of frames).
MAX_BODY_BYTES = 4 * 1024 * 1024
#: Bodies waiting for (or in) the worker before new ones are refused with 503.
MAX_PENDING = 8
#: Frames the worker handles between giving the interpreter to other threads, and for how long:
#: a real sleep, not ``sleep(0)``, which gives the GIL back but usually takes it again before the
#: event loop's thread has woken up. (10 000 frames pay 10000/32 x 0.2 ms = 60 ms for it.)
YIELD_EVERY = 32
YIELD_S = 0.0002
#: At most this many error messages are returned for one batch (all are counted).
MAX_REPORTED_ERRORS = 10

Item = tuple[str, Any]
"""(where, decoded object), or (where, FrameFormatError) for a line that did not decode."""


class TooLarge(FrameFormatError):
    """A body over a size or count limit (413, ``too_large``)."""


class Busy(Exception):
    """The worker has :data:`MAX_PENDING` bodies already (503, ``busy``)."""


def frame_items(body: bytes, content_type: str) -> list[Item]:
    """One frame object, a JSON array of them, or JSON Lines (each line judged on its own).

    Raises FrameFormatError only when the body as a whole cannot be read (empty, over a limit, or
    a JSON document that does not parse).
    """
    text = body.strip()
    if not text:
        raise FrameFormatError("body", "empty body: send a frame object, an array or JSON Lines")
    ndjson = "ndjson" in content_type or "jsonl" in content_type
    if not ndjson and text[:1] in (b"{", b"["):
        obj = decode_json(text, "body", max_bytes=None)
        if isinstance(obj, list):
            if len(obj) > MAX_BODY_FRAMES:
                raise TooLarge(
                    "body", f"{len(obj)} frames, over the limit of {MAX_BODY_FRAMES} per body"
                )
            return [(f"frames[{i}]", item) for i, item in enumerate(obj)]
        return [("frame", obj)]
    lines = text.count(b"\n") + 1
    if lines > MAX_BODY_FRAMES + (1 if b'"format"' in text[:200] else 0):  # (+ a header line)
        raise TooLarge(
            "body", f"{lines} lines, over the limit of {MAX_BODY_FRAMES} frames per body"
        )
    items: list[Item] = []
    for i, line in enumerate(text.split(b"\n"), 1):
        if line.strip():
            try:
                items.append((f"line {i}", decode_json(line, f"line {i}", MAX_LINE_BYTES)))
            except FrameFormatError as error:
                items.append((f"line {i}", error))
            if i % YIELD_EVERY == 0:
                time.sleep(YIELD_S)
    return items


def ingest_items(runtime: Runtime, items: list[Item], producer: Producer) -> dict[str, Any]:
    """Submits every frame on its own: good ones are queued, bad ones counted and reported.

    A first item that is a header (``{"format": "pointbot-frames", ...}``) applies to the rest,
    as in a file.
    """
    target = runtime.source
    assert isinstance(target, IngestTarget)  # the routes refuse other sources (409)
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
            last_t = submit_obj(target, obj, where, header, producer)
            accepted += 1
        except IngestError as error:
            rejected += 1
            runtime.input_errors.count("frame_format", str(error))
            if len(errors) < MAX_REPORTED_ERRORS:
                errors.append(error)
        if n % YIELD_EVERY == YIELD_EVERY - 1:
            time.sleep(YIELD_S)  # let the event loop have the interpreter
    outcome: dict[str, Any] = {"accepted": accepted, "rejected": rejected, "t": last_t}
    if errors:
        outcome.update(
            error="frame_format",
            message=str(errors[0]),
            where=errors[0].where,
            errors=[str(e) for e in errors],
        )
    return outcome


def parse_and_ingest(
    runtime: Runtime, body: bytes, content_type: str, producer: Producer
) -> dict[str, Any]:
    """The whole job of one body; a body-level problem becomes an ``error`` outcome, counted."""
    if len(body) > MAX_BODY_BYTES:
        message = f"body: {len(body)} bytes, over the limit of {MAX_BODY_BYTES}"
        runtime.input_errors.count("too_large", message)
        return {"error": "too_large", "message": message, "status": 413}
    try:
        items = frame_items(body, content_type)
    except TooLarge as error:
        runtime.input_errors.count("too_large", str(error))
        return {"error": "too_large", "message": str(error), "where": error.where, "status": 413}
    except FrameFormatError as error:
        runtime.input_errors.count("frame_format", str(error))
        return {"error": "frame_format", "message": str(error), "where": error.where}
    return ingest_items(runtime, items, producer)


class ParseWorker:
    """One thread that parses ingest bodies, with at most :data:`MAX_PENDING` waiting."""

    def __init__(self, max_pending: int = MAX_PENDING) -> None:
        self._executor = ThreadPoolExecutor(1, thread_name_prefix="pointbot-ingest-parse")
        self._lock = threading.Lock()
        self._pending = 0
        self.max_pending = max_pending
        self.refused = 0
        """Bodies refused because the worker was full (``ingest_busy`` in health)."""

    @property
    def pending(self) -> int:
        with self._lock:
            return self._pending

    async def run(self, job: Callable[[], dict[str, Any]]) -> dict[str, Any]:
        """``job()`` on the worker thread; raises Busy at once when too many wait."""
        with self._lock:
            if self._pending >= self.max_pending:
                self.refused += 1
                raise Busy(f"{self._pending} ingest bodies are being parsed; try again")
            self._pending += 1
        try:
            loop = asyncio.get_running_loop()
            return await loop.run_in_executor(self._executor, job)
        finally:
            with self._lock:
                self._pending -= 1

    def shutdown(self) -> None:
        self._executor.shutdown(wait=False, cancel_futures=True)
