"""Helpers shared by the server, API and browser tests: gesture frames and a WebSocket reader."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from typing import Any

from websockets.sync.client import connect

from app.device.frame_format import frame_to_obj
from app.device.synthetic import SyntheticPerson, VirtualOperator
from app.device.synthetic.operator import RenderedGesture
from app.pipeline.skeleton import Frame

#: Generous: a loaded CI machine may be slow, and a wait only ends early when the content is seen.
WAIT_S = 20.0

#: pointbot takes state-changing requests only as JSON (an HTML form cannot send them).
JSON_HEADERS = {"content-type": "application/json"}


def gesture(heading_deg: float, t0: float = 0.0, body_id: str = "1") -> RenderedGesture:
    """A clean pointing gesture (raise, hold 1.8 s, lower) by one synthetic person."""
    operator = VirtualOperator(SyntheticPerson(body_id=body_id))
    return operator.point(heading_deg, t0=t0)


def frame_objects(frames: list[Frame]) -> list[dict[str, Any]]:
    return [frame_to_obj(f) for f in frames]


class EventSocket:
    """A ``/ws/events`` client that collects events until a predicate holds."""

    def __init__(self, url: str) -> None:
        self.socket = connect(url, open_timeout=WAIT_S, proxy=None)
        self.events: list[dict[str, Any]] = []
        self._cursor = 0

    def wait_for(
        self, predicate: Callable[[dict[str, Any]], bool], timeout: float = WAIT_S
    ) -> dict[str, Any]:
        # Only events after the previous match count: waits read the stream in order.
        while self._cursor < len(self.events):
            event = self.events[self._cursor]
            self._cursor += 1
            if predicate(event):
                return event
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                message = self.socket.recv(timeout=max(0.01, deadline - time.monotonic()))
            except TimeoutError:
                break
            event = json.loads(message)
            self.events.append(event)
            self._cursor = len(self.events)
            if predicate(event):
                return event
        kinds = [e.get("type") for e in self.events]
        raise AssertionError(f"no matching event within {timeout} s; got {kinds}")

    def close(self) -> None:
        self.socket.close()

    def __enter__(self) -> EventSocket:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()
