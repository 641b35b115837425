"""Per-producer time bases for network ingest: several trackers, one increasing stream.

Each producer (one WebSocket connection, or one HTTP producer id) keeps its own clock: its
``t`` must increase among *its* frames only, so interleaved producers no longer reject each
other's frames. Its frames are moved onto the server's stream by a fixed offset chosen at its
first frame (the server stream's time "now"), which keeps every producer's own intervals (hold
timing) exact. The very first producer's offset is 0, so a single producer's ``t`` comes through
unchanged.

A ``t`` that is absurd is refused and changes nothing: non-finite, beyond ±:data:`MAX_ABS_T`
seconds, or jumping ahead more than :data:`MAX_JUMP_S` beyond the wall time since that producer's
previous frame (``t = 1e300`` would otherwise become the time every later frame had to beat). A
producer silent for :data:`IDLE_FORGET_S` is forgotten, so a restarted tracker whose clock began
again at 0 is taken as a new producer. At most :data:`MAX_PRODUCERS` are known at once.

The merged stream must increase strictly (the recognizer's timing depends on it): a frame that
would land at or before the previous merged frame is placed :data:`MIN_STEP_S` after it and
counted as ``clamped``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

from app.device.frame_format import FrameFormatError

#: |t| beyond this many seconds (about 317 years) is not a timestamp.
MAX_ABS_T = 1e10
#: The most a producer's t may run ahead of the wall time since its previous frame (s).
MAX_JUMP_S = 60.0
#: A producer not heard from for this long is forgotten (its next frame sets a new time base).
IDLE_FORGET_S = 10.0
MAX_PRODUCERS = 64
MIN_STEP_S = 1e-6


@dataclass(slots=True)
class _Producer:
    offset: float
    last_t: float
    last_wall: float
    frames: int = 0


class ProducerClocks:
    """Maps each producer's ``t`` onto one strictly increasing stream; not thread-safe (the
    ingest source calls it under its lock)."""

    def __init__(self, clock: Callable[[], float] = time.monotonic) -> None:
        self._clock = clock
        self._producers: dict[str, _Producer] = {}
        self._origin: tuple[float, float] | None = None
        """(stream t, wall time) of the first frame ever: the stream's time line."""
        self._last_out = -math.inf
        self.clamped = 0

    def map(self, producer: str, t: float, where: str) -> float:
        """The stream time of ``producer``'s frame at ``t``; raises FrameFormatError, changing
        nothing, when ``t`` is absurd or does not increase for that producer."""
        if not math.isfinite(t) or abs(t) > MAX_ABS_T:
            raise FrameFormatError(where, f"t={t} is not a usable timestamp (|t| <= {MAX_ABS_T:g})")
        now = self._clock()
        state = self._producers.get(producer)
        if state is not None and now - state.last_wall > IDLE_FORGET_S:
            del self._producers[producer]
            state = None
        if state is None:
            state = self._new_producer(producer, t, now, where)
        else:
            if t <= state.last_t:
                raise FrameFormatError(
                    where, f"t={t} does not increase (previous t={state.last_t})"
                )
            allowed = (now - state.last_wall) + MAX_JUMP_S
            if t - state.last_t > allowed:
                raise FrameFormatError(
                    where,
                    f"t={t} jumps {t - state.last_t:.3g} s ahead of the previous t={state.last_t} "
                    f"(at most {allowed:.3g} s here); frame refused",
                )
        out = t + state.offset
        if out <= self._last_out:
            out = self._last_out + MIN_STEP_S
            self.clamped += 1
        state.last_t, state.last_wall = t, now
        state.frames += 1
        self._last_out = out
        return out

    def forget(self, producer: str) -> None:
        """Drops a producer's time base (its WebSocket closed)."""
        self._producers.pop(producer, None)

    @property
    def count(self) -> int:
        return len(self._producers)

    def _new_producer(self, producer: str, t: float, now: float, where: str) -> _Producer:
        if len(self._producers) >= MAX_PRODUCERS:
            for name, other in list(self._producers.items()):
                if now - other.last_wall > IDLE_FORGET_S:
                    del self._producers[name]
            if len(self._producers) >= MAX_PRODUCERS:
                raise FrameFormatError(
                    where, f"too many producers at once (at most {MAX_PRODUCERS}); frame refused"
                )
        if self._origin is None:
            self._origin = (t, now)
            offset = 0.0
        else:
            stream_t, wall = self._origin
            stream_now = max(stream_t + (now - wall), self._last_out)
            offset = stream_now - t
        state = _Producer(offset=offset, last_t=-math.inf, last_wall=now)
        self._producers[producer] = state
        return state
