"""The one interface every skeleton source has, and the factory that opens one by name.

The server, ``pointbot record`` and the tests treat every source alike::

    source = open_source("replay", path="walk.jsonl")      # or "synthetic", "ingest", ...
    source.start()
    while (frame := source.read(timeout=0.1)) is not None or not source.status().finished:
        ...                                                 # None: nothing within the timeout
    source.stop()

or simply ``for frame in iter_frames(source): ...``. ``read`` raises :class:`EndOfStream` once a
finite source (a replay without looping, a scenario) has delivered its last frame; live sources
never end. A replay whose file is corrupt halfway raises that ``FrameFormatError`` from ``read``
once (also recorded in ``status()``), then ``EndOfStream``. One consumer thread calls ``read``.
Real-time pacing (30 Hz synthetic, replay at recorded speed) happens inside ``read``,
driven by an injectable clock so tests never depend on the wall clock.

Sources are opened by name through the one registry, :mod:`app.device.registry` (``synthetic``,
``scenario``, ``replay``, ``ingest``, ``azure-kinect``, and the ``--source`` grammar).
"""

from __future__ import annotations

import threading
import time
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

from pydantic import BaseModel, Field

from app.pipeline.skeleton import Frame

Clock = Callable[[], float]
Sleep = Callable[[float], None]


class EndOfStream(Exception):
    """A finite source has delivered its last frame."""


class SourceStatus(BaseModel):
    """What the GUI and ``/api/status`` show about a source."""

    name: str = Field(description="The source's name as given to open_source.")
    connected: bool = Field(description="Frames can arrive: the file is open, the sensor runs.")
    running: bool = Field(default=False, description="Between start() and stop().")
    finished: bool = Field(default=False, description="A finite source delivered its last frame.")
    frame_rate_hz: float = Field(
        default=0.0, description="Recent rate of delivered frames (frame time)."
    )
    frames: int = Field(default=0, description="Frames delivered by read().")
    frames_dropped: int = Field(
        default=0, description="Frames lost: queue overflow or sensor drops."
    )
    errors: int = Field(default=0, description="Rejected inputs or sensor errors so far.")
    last_error: str | None = Field(default=None, description="The latest error, for the operator.")
    detail: dict[str, Any] = Field(default_factory=dict, description="Source-specific extras.")


@runtime_checkable
class FrameSource(Protocol):
    """Anything that delivers :class:`Frame` objects; see the module docstring for the contract."""

    name: str

    def start(self) -> None:
        """Opens the file/sensor/generator; idempotent. ``read`` also starts implicitly."""

    def stop(self) -> None:
        """Releases resources and wakes a blocked ``read``; idempotent."""

    def read(self, timeout: float | None = None) -> Frame | None:
        """The next frame, waiting at most ``timeout`` s (None: as long as it takes).

        Returns None when nothing arrived in time (or the source is stopped); raises
        :class:`EndOfStream` after a finite source's last frame.
        """

    def status(self) -> SourceStatus: ...


class RateMeter:
    """Frame rate over the last ``window`` frames, from the frames' own timestamps."""

    def __init__(self, window: int = 30) -> None:
        self._times: deque[float] = deque(maxlen=window)

    def add(self, t: float) -> None:
        self._times.append(t)

    @property
    def rate_hz(self) -> float:
        if len(self._times) < 2:
            return 0.0
        span = self._times[-1] - self._times[0]
        return (len(self._times) - 1) / span if span > 0 else 0.0


@dataclass(slots=True)
class SourceCounters:
    """What every source counts for its status: frames delivered and their rate, frames
    dropped, errors and the last one. One place, so every source reports them alike."""

    frames: int = 0
    dropped: int = 0
    errors: int = 0
    last_error: str | None = None
    rate: RateMeter = field(default_factory=RateMeter)

    def delivered(self, t: float) -> None:
        """One frame (stream time ``t``) handed on."""
        self.frames += 1
        self.rate.add(t)

    def error(self, message: str) -> None:
        self.errors += 1
        self.last_error = message

    def status(
        self, name: str, *, connected: bool, running: bool, finished: bool, detail: dict[str, Any]
    ) -> SourceStatus:
        return SourceStatus(
            name=name,
            connected=connected,
            running=running,
            finished=finished,
            frame_rate_hz=round(self.rate.rate_hz, 3),
            frames=self.frames,
            frames_dropped=self.dropped,
            errors=self.errors,
            last_error=self.last_error,
            detail=detail,
        )


class PulledSource:
    """Base of sources that generate frames on demand (synthetic, scenario, replay).

    Subclasses implement :meth:`_open` and :meth:`_next` (raising :class:`EndOfStream` at the end).
    With ``realtime`` the frame at stream time ``t`` is released at ``t / speed`` seconds of
    ``clock`` after the first; otherwise frames come as fast as they are asked for.
    """

    def __init__(
        self,
        name: str,
        realtime: bool = True,
        speed: float = 1.0,
        clock: Clock | None = None,
        sleep: Sleep | None = None,
    ) -> None:
        if speed <= 0:
            raise ValueError(f"speed must be positive, got {speed}")
        self.name = name
        self.realtime = realtime
        self.speed = speed
        self._clock = clock or time.monotonic
        self._sleep = sleep
        self._stopped = threading.Event()
        self._lock = threading.RLock()
        self._running = False
        self._finished = False
        self._pending: Frame | None = None
        self._anchor: tuple[float, float] | None = None  # (stream t, clock) of the first frame
        self._counts = SourceCounters()

    # -- subclass hooks -------------------------------------------------------------------------
    def _open(self) -> None:
        """Prepares the stream (opens files); called by start()."""

    def _next(self) -> Frame:
        raise NotImplementedError

    def _close(self) -> None:
        """Releases what _open acquired."""

    def _detail(self) -> dict[str, Any]:
        return {}

    def _connected(self) -> bool:
        return self._running

    # -- the FrameSource interface ---------------------------------------------------------------
    def start(self) -> None:
        with self._lock:
            if self._running:
                return
            self._stopped.clear()
            try:
                self._open()
            except Exception as error:
                self._record_error(error)
                raise
            self._running = True

    def stop(self) -> None:
        with self._lock:
            self._stopped.set()
            if self._running:
                self._running = False
                self._close()

    def read(self, timeout: float | None = None) -> Frame | None:
        if not self._running and not self._stopped.is_set():
            self.start()
        if self._stopped.is_set():
            return None
        with self._lock:
            if self._pending is None:
                if self._finished:
                    raise EndOfStream(self.name)
                try:
                    self._pending = self._next()
                except EndOfStream:
                    self._finished = True
                    raise
                except Exception as error:
                    self._record_error(error)
                    raise
            frame = self._pending
        if self.realtime and not self._wait_until_due(frame.t, timeout):
            return None
        with self._lock:
            self._pending = None
            self._counts.delivered(frame.t)
        return frame

    def status(self) -> SourceStatus:
        return self._counts.status(
            self.name,
            connected=self._connected(),
            running=self._running,
            finished=self._finished,
            detail=self._detail(),
        )

    # -- helpers ---------------------------------------------------------------------------------
    def _record_error(self, error: BaseException | str) -> None:
        self._counts.error(str(error))

    def _reanchor(self) -> None:
        """Forgets the pacing anchor, e.g. after the stream's time jumped."""
        self._anchor = None

    def _wait_until_due(self, t: float, timeout: float | None) -> bool:
        now = self._clock()
        if self._anchor is None:
            self._anchor = (t, now)
        due = self._anchor[1] + (t - self._anchor[0]) / self.speed
        deadline = None if timeout is None else now + timeout
        while True:
            now = self._clock()
            if now >= due:
                return True
            if self._stopped.is_set():
                return False
            limit = due if deadline is None else min(due, deadline)
            if deadline is not None and now >= deadline:
                return False
            delay = max(limit - now, 0.0)
            if self._sleep is not None:
                self._sleep(delay)
            else:
                self._stopped.wait(delay)


def iter_frames(source: FrameSource, timeout: float | None = None) -> Iterator[Frame]:
    """Yields a source's frames until it ends (finite sources) or is stopped.

    ``timeout`` bounds each wait; a wait that yields nothing is skipped, not the end.
    """
    source.start()
    while True:
        try:
            frame = source.read(timeout)
        except EndOfStream:
            return
        if frame is not None:
            yield frame
        elif not source.status().running:
            return
