"""The dead-man rule's clock: notices when the frame source has gone silent.

The recognizer is pure and lives on frame time, so a source that simply stops sending would
freeze it mid-gesture, with the robot following the last command for ever. The live loop owns
the wall clock instead: it tells this watchdog about every frame and asks it, between reads,
whether the silence has lasted ``source.stall_timeout_s``. The watchdog fires once per silence
(until the next frame) and reports, for ``/api/health``, whether the source is stalled now and how
long it has been silent.

It fires :data:`MARGIN_S` before the timeout, so that the loop's read granularity and the event
handling still end the gesture and stop the robot *within* the timeout of the last frame.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

#: How much earlier than the timeout the watchdog fires (the loop's latency budget).
MARGIN_S = 0.05
#: The loop never blocks on a read longer than this, so a stop request is seen quickly.
MAX_READ_S = 0.1


@dataclass(frozen=True, slots=True)
class StallState:
    """What health shows: the silence now and how often the source stalled."""

    stalled: bool
    silent_s: float | None
    """Wall seconds since the last frame (None before the first one)."""
    stalls: int
    last_stall_s: float | None
    """How long after its last frame the latest stall fired (the dead-man's reaction)."""


class StallWatchdog:
    """Wall-clock silence detection for one frame source; thread-safe reads, one writer."""

    def __init__(
        self, timeout_s: Callable[[], float], clock: Callable[[], float] = time.monotonic
    ) -> None:
        self._timeout_s = timeout_s
        self._clock = clock
        self._lock = threading.Lock()
        self._last_frame: float | None = None
        self._stalled = False
        self._stalls = 0
        self._last_stall_s: float | None = None

    def frame_seen(self) -> None:
        with self._lock:
            self._last_frame = self._clock()
            self._stalled = False

    def read_timeout(self) -> float:
        """How long the loop may wait for the next frame before it must check again."""
        with self._lock:
            if self._last_frame is None or self._stalled:
                return MAX_READ_S
            due = self._last_frame + self._timeout_s() - MARGIN_S
        return min(MAX_READ_S, max(0.001, due - self._clock()))

    def check(self) -> bool:
        """True exactly once per silence, when it has lasted (almost) the timeout."""
        with self._lock:
            if self._last_frame is None or self._stalled:
                return False
            silent = self._clock() - self._last_frame
            if silent < self._timeout_s() - MARGIN_S:
                return False
            self._stalled = True
            self._stalls += 1
            self._last_stall_s = silent
            return True

    def state(self) -> StallState:
        with self._lock:
            silent = None if self._last_frame is None else self._clock() - self._last_frame
            return StallState(self._stalled, silent, self._stalls, self._last_stall_s)
