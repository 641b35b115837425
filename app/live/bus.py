"""The event bus: a bounded, thread-safe event history with increasing ids, plus push subscribers.

The REST API pages through the history (``GET /api/events?since=ID``); the WebSockets and the
GUI's event log subscribe.
"""

from __future__ import annotations

import logging
import threading
import time
from collections import Counter, deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from app.pipeline.events import Event

log = logging.getLogger("pointbot.runtime")

#: Events kept for ``GET /api/events``; older ones are dropped (the ids keep increasing).
EVENT_HISTORY = 2000


@dataclass(frozen=True, slots=True)
class EventRecord:
    """One published event: its bus ``id`` (increasing by one), the wall time, the event.

    ``to_json()`` is what the API sends: ``{"id": ..., "wall_time": ..., **event.to_json()}``,
    computed once, however many clients it goes to.
    """

    id: int
    wall_time: float
    event: Event
    _json: dict[str, Any] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        wire = {"id": self.id, "wall_time": self.wall_time, **self.event.to_json()}
        object.__setattr__(self, "_json", wire)

    @property
    def type(self) -> str:
        return self.event.type

    def to_json(self) -> dict[str, Any]:
        return self._json

    def __getitem__(self, key: str) -> Any:
        """A field by its wire name (``record["type"]``)."""
        return self._json[key]

    def get(self, key: str, default: Any = None) -> Any:
        return self._json.get(key, default)


Subscriber = Callable[[EventRecord], None]


class EventBus:
    """A bounded, thread-safe event history with increasing ids, plus push subscribers.

    Subscribers are called on the publishing thread and must not block (the WebSocket handler
    hands each event to its event loop with ``call_soon_threadsafe``).
    """

    def __init__(self, history: int = EVENT_HISTORY) -> None:
        self._lock = threading.Lock()
        self._history: deque[EventRecord] = deque(maxlen=history)
        self._next_id = 1
        self._subscribers: list[Subscriber] = []
        self.counts: Counter[str] = Counter()

    def publish(self, event: Event) -> EventRecord:
        """Stamps an id and the wall time on ``event``, stores it, pushes it."""
        with self._lock:
            record = EventRecord(self._next_id, time.time(), event)
            self._next_id += 1
            self._history.append(record)
            self.counts[event.type] += 1
            subscribers = tuple(self._subscribers)
        for subscriber in subscribers:
            try:
                subscriber(record)
            except Exception:  # a broken view must not break the pipeline
                log.exception("event subscriber failed")
        return record

    def since(self, after_id: int = 0, limit: int = 100) -> list[EventRecord]:
        """Events with ``id > after_id``, oldest first, at most ``limit``."""
        with self._lock:
            return [e for e in self._history if e.id > after_id][:limit]

    def latest(self, limit: int) -> list[EventRecord]:
        with self._lock:
            return list(self._history)[-limit:] if limit > 0 else []

    @property
    def last_id(self) -> int:
        with self._lock:
            return self._next_id - 1

    @property
    def oldest_id(self) -> int | None:
        with self._lock:
            return self._history[0].id if self._history else None

    def subscribe(self, subscriber: Subscriber) -> Callable[[], None]:
        """Adds a push subscriber; returns the function that removes it."""
        with self._lock:
            self._subscribers.append(subscriber)

        def unsubscribe() -> None:
            with self._lock:
                if subscriber in self._subscribers:
                    self._subscribers.remove(subscriber)

        return unsubscribe

    @property
    def subscriber_count(self) -> int:
        with self._lock:
            return len(self._subscribers)
