"""``/api/events`` and ``/ws/events``: the gesture and robot events, paged or pushed.

A WebSocket client that reads too slowly has events dropped (counted as ``ws_dropped``), never
slows the pipeline down. On shutdown :func:`close_event_sockets` closes every socket (1001).
"""

from __future__ import annotations

import asyncio
import contextlib
import json
from typing import Any

from fastapi import APIRouter, FastAPI, Query, WebSocket

from app.api.deps import RuntimeDep
from app.api.models import EventsOut
from app.live.bus import EventRecord
from app.pipeline.events import event_json_schema

#: Events a slow WebSocket client may fall behind before events to it are dropped (and counted).
WS_QUEUE = 1000

router = APIRouter(tags=["events"])

# Markers a handler's queue may hold besides events (compared by identity).
_SHUTDOWN: Any = object()
_GONE: Any = object()


@router.get("/api/events", response_model=EventsOut)
def events(
    runtime: RuntimeDep,
    since: int = Query(0, ge=0, description="Return events with id greater than this."),
    limit: int = Query(100, ge=1, le=1000),
) -> EventsOut:
    """The bounded event history, oldest first; ids increase by one per event."""
    return EventsOut(
        events=[record.to_json() for record in runtime.bus.since(since, limit)],
        last_id=runtime.bus.last_id,
        oldest_id=runtime.bus.oldest_id,
    )


@router.get("/api/schema/events")
def events_schema() -> dict[str, Any]:
    """The JSON Schema of one event (a union tagged by ``type``), as the API sends them."""
    return event_json_schema()


@router.websocket("/ws/events")
async def ws_events(socket: WebSocket, runtime: RuntimeDep, since: int | None = None) -> None:
    """Every event as one JSON text message as it happens; ``?since=ID`` replays first."""
    await socket.accept()
    state = socket.app.state
    loop = asyncio.get_running_loop()
    queue: asyncio.Queue[EventRecord] = asyncio.Queue(WS_QUEUE)

    def push(record: EventRecord) -> None:
        def put() -> None:
            try:
                queue.put_nowait(record)
            except asyncio.QueueFull:
                state.ws_dropped += 1

        with contextlib.suppress(RuntimeError):  # the loop closed under us: nothing to do
            loop.call_soon_threadsafe(put)

    unsubscribe = runtime.bus.subscribe(push)
    closers = state.ws_closers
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
                await socket.send_text(json.dumps(record.to_json()))
                sent = record.id
        while True:
            record = await queue.get()
            if record is _GONE:
                break
            if record is _SHUTDOWN:
                await socket.close(1001)
                break
            if record.id <= sent:
                continue
            await socket.send_text(json.dumps(record.to_json()))
            sent = record.id
    except Exception:  # the client went away mid-send: nothing left to do for it
        pass
    finally:
        watcher.cancel()
        unsubscribe()
        closers.discard(closer)


def close_event_sockets(api: FastAPI) -> None:
    """Asks every ``/ws/events`` handler to close its socket (1001, going away), from any
    thread, so a shutdown does not wait for clients that would never hang up; closes the
    ``/ws/frames`` sockets too."""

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
