"""Counters the pipeline keeps for ``/api/health`` and the GUI's status panel."""

from __future__ import annotations

import threading
import time
from collections import Counter, deque
from dataclasses import dataclass, field
from typing import Any


@dataclass(slots=True)
class Stats:
    """Counters and rates for ``/api/health`` and the status panel (loop thread writes)."""

    started_wall: float = field(default_factory=time.time)
    frames: int = 0
    frame_rate_hz: float = 0.0
    recognizer_ms: float = 0.0
    recognizer_ms_max: float = 0.0
    loop_errors: int = 0
    last_loop_error: str | None = None
    restarts: int = 0
    finished: bool = False
    """A finite source (a replay without looping) delivered its last frame."""
    """Times the stream's t went backwards (a replay looping) and the recognizer was reset."""
    _last_arrival: float | None = None
    _arrivals: deque[float] = field(default_factory=lambda: deque(maxlen=31))
    """Wall times of the last frames: the rate over them (a mean of instantaneous rates would
    overstate a bursty stream)."""

    def frame_arrived(self, recognizer_s: float) -> None:
        now = time.perf_counter()
        self._arrivals.append(now)
        if len(self._arrivals) >= 2:
            span = self._arrivals[-1] - self._arrivals[0]
            self.frame_rate_hz = (len(self._arrivals) - 1) / span if span > 0 else 0.0
        self._last_arrival = now
        ms = recognizer_s * 1000.0
        self.recognizer_ms = ms if self.frames == 0 else 0.9 * self.recognizer_ms + 0.1 * ms
        self.recognizer_ms_max = max(self.recognizer_ms_max, ms)
        self.frames += 1

    def stalled(self, after_s: float = 1.0) -> None:
        """Decays the frame rate to 0 when no frame came for a while (so the GUI shows it)."""
        if self._last_arrival is not None and time.perf_counter() - self._last_arrival > after_s:
            self.frame_rate_hz = 0.0


class InputErrors:
    """Counts rejected input by kind ("frame_format", "json", "too_large", "config") with the
    last message, for ``/api/health``; thread-safe."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self.counts: Counter[str] = Counter()
        self.last: str | None = None

    def count(self, kind: str, message: str) -> None:
        with self._lock:
            self.counts[kind] += 1
            self.last = f"{kind}: {message}"[:500]

    def as_dict(self) -> dict[str, Any]:
        with self._lock:
            return {
                "counts": dict(self.counts),
                "total": sum(self.counts.values()),
                "last": self.last,
            }
