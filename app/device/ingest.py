"""The network ingest source: frames pushed by external trackers, queued for the recognizer.

The server's ``POST /api/frames`` and ``WS /ws/frames`` hand what they receive to
:meth:`IngestSource.submit_text` / :meth:`IngestSource.submit_obj`. Those calls validate with the
frame codec (:mod:`app.device.frame_format`), never block, and never let one bad frame affect the
others: an invalid frame raises :class:`~.frame_format.FrameFormatError` (or is reported in
the :class:`IngestReport` of a multi-line body) and is counted. The queue is bounded; under
overload the *oldest* frame is dropped (a pointing recognizer wants the newest pose) and counted.

Every producer has its own clock (:mod:`app.device.producer_clock`): ``t`` must increase among
one producer's frames, as in a file (the recognizer's hold timing depends on it), and frames are
moved onto one increasing stream. A producer is named by the ``producer`` argument: each
WebSocket connection is one, each HTTP producer id is one, unnamed HTTP posts share one. Bodies of
producers that give themselves a name (``?producer=cam-a``) are kept apart by prefixing their ids
(``cam-a/1``); unnamed producers' ids pass unchanged, so one tracker's ids look as it sent them.
"""

from __future__ import annotations

import dataclasses
import re
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Any

from app.device.frame_format import (
    FrameFormatError,
    Header,
    decode_json,
    frame_from_obj,
    is_header,
    parse_header,
)
from app.device.producer_clock import ProducerClocks
from app.device.source import Clock, SourceCounters, SourceStatus
from app.pipeline.skeleton import Frame

#: At most this many error messages are kept in an :class:`IngestReport`.
MAX_REPORTED_ERRORS = 10
#: A JSON Lines body with more frames than this is refused beyond them (10 s of 6 bodies at 30 Hz
#: is 300 frames; this leaves room for batch uploads of a whole recording's minute).
MAX_BODY_FRAMES = 10_000
#: What a producer may call itself (it becomes the prefix of its bodies' ids).
PRODUCER_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,31}$")
DEFAULT_PRODUCER = "~default"


@dataclasses.dataclass(frozen=True, slots=True)
class Producer:
    """Who sent a frame: ``key`` selects its clock, ``prefix`` (if any) tags its body ids."""

    key: str = DEFAULT_PRODUCER
    prefix: str | None = None

    @classmethod
    def named(cls, name: str) -> Producer:
        """A producer that names itself; raises FrameFormatError for a bad name."""
        if not PRODUCER_NAME.match(name):
            raise FrameFormatError(
                "producer", f"{name[:40]!r} must be 1-32 letters, digits, '_', '.' or '-'"
            )
        return cls(key=name, prefix=name)


@dataclass(slots=True)
class IngestReport:
    """What happened to a multi-frame submission (a JSON Lines body)."""

    accepted: int = 0
    rejected: int = 0
    errors: list[str] = field(default_factory=list)

    def to_obj(self) -> dict[str, Any]:
        return {"accepted": self.accepted, "rejected": self.rejected, "errors": self.errors}


class IngestSource:
    """A bounded, thread-safe, drop-oldest queue of validated frames behind the ingest endpoints."""

    def __init__(
        self, maxsize: int = 256, idle_timeout_s: float = 2.0, clock: Clock | None = None
    ) -> None:
        if maxsize < 1:
            raise ValueError(f"maxsize must be at least 1, got {maxsize}")
        self.name = "ingest"
        self.maxsize = maxsize
        self.idle_timeout_s = idle_timeout_s
        self._clock = clock or time.monotonic
        self._queue: deque[Frame] = deque()
        self._cond = threading.Condition()
        self._running = False
        self._stopped = False
        self._clocks = ProducerClocks(self._clock)
        self._last_submit: float | None = None
        self._counts = SourceCounters()
        self._accepted = 0

    # -- producer side ---------------------------------------------------------------------------
    def submit_obj(
        self,
        obj: Any,
        where: str = "frame",
        header: Header | None = None,
        producer: Producer | None = None,
    ) -> Frame:
        """Validates and queues one decoded frame object; raises FrameFormatError if invalid.

        Returns the frame as the producer sent it (its own ``t`` and body ids).
        """
        try:
            frame = frame_from_obj(obj, where, header or Header())
        except FrameFormatError as error:
            self._count_error(str(error))
            raise
        return self.submit_frame(frame, where, producer)

    def submit_line(
        self, text: str | bytes, where: str = "frame", producer: Producer | None = None
    ) -> Frame:
        """Decodes, validates and queues one JSON frame (a WebSocket message)."""
        try:
            obj = decode_json(text, where)
        except FrameFormatError as error:
            self._count_error(str(error))
            raise
        return self.submit_obj(obj, where, producer=producer)

    def submit_text(self, body: str | bytes, producer: Producer | None = None) -> IngestReport:
        """Queues a JSON Lines body (an optional header line first); never raises on bad frames.

        Each line is judged on its own: the good ones are queued, the bad ones counted and their
        errors (naming the line) reported.
        """
        if isinstance(body, bytes):
            try:
                body = body.decode("utf-8")
            except UnicodeDecodeError as error:
                report = IngestReport(rejected=1, errors=[f"body: not UTF-8 ({error})"])
                self._count_error(report.errors[0])
                return report
        report = IngestReport()
        header = Header()
        lines = body.splitlines()
        if len(lines) > MAX_BODY_FRAMES + 1:
            message = f"body has {len(lines)} lines, over the limit of {MAX_BODY_FRAMES} frames"
            self._count_error(message)
            return IngestReport(rejected=len(lines), errors=[message])
        for line_no, line in enumerate(lines, start=1):
            if not line.strip():
                continue
            where = f"line {line_no}"
            try:
                try:
                    obj = decode_json(line, where)
                    if line_no == 1 and is_header(obj):
                        header = parse_header(obj, where)
                        continue
                except FrameFormatError as error:
                    self._count_error(str(error))
                    raise
                self.submit_obj(obj, where, header, producer)  # counts its own errors
                report.accepted += 1
            except FrameFormatError as error:
                report.rejected += 1
                if len(report.errors) < MAX_REPORTED_ERRORS:
                    report.errors.append(str(error))
        return report

    def submit_frame(
        self, frame: Frame, where: str = "frame", producer: Producer | None = None
    ) -> Frame:
        """Queues an already-built frame (in-process producers); its producer's t must increase.

        Returns ``frame`` (the producer's view); the queued copy is on the stream's time line.
        """
        producer = producer or Producer()
        sent = frame
        with self._cond:
            try:
                t = self._clocks.map(producer.key, frame.t, where)
            except FrameFormatError as error:
                self._count_error(str(error), locked=True)
                raise
            if t != frame.t or producer.prefix is not None:
                bodies = frame.bodies
                if producer.prefix is not None:
                    bodies = tuple(
                        dataclasses.replace(b, id=f"{producer.prefix}/{b.id}") for b in bodies
                    )
                frame = Frame(t, bodies)
            self._last_submit = self._clock()
            if len(self._queue) >= self.maxsize:
                self._queue.popleft()
                self._counts.dropped += 1
            self._queue.append(frame)
            self._accepted += 1
            self._cond.notify()
        return sent

    def forget_producer(self, producer: Producer) -> None:
        """Drops a producer's time base (its connection closed): a new one starts afresh."""
        with self._cond:
            self._clocks.forget(producer.key)

    def _count_error(self, message: str, locked: bool = False) -> None:
        if locked:
            self._counts.error(message)
            return
        with self._cond:
            self._counts.error(message)

    # -- consumer side (the FrameSource interface) ----------------------------------------------
    def start(self) -> None:
        with self._cond:
            self._running = True
            self._stopped = False

    def stop(self) -> None:
        """Wakes a blocked reader; reads return None until :meth:`start` (producers still queue)."""
        with self._cond:
            self._running = False
            self._stopped = True
            self._cond.notify_all()

    def read(self, timeout: float | None = None) -> Frame | None:
        """The oldest queued frame, waiting up to ``timeout``; None if none came or stopped."""
        with self._cond:
            if self._stopped:
                return None
            self._running = True
            if not self._queue:
                self._cond.wait_for(lambda: self._queue or self._stopped, timeout)
            if not self._queue or self._stopped:
                return None
            frame = self._queue.popleft()
            self._counts.delivered(frame.t)
            return frame

    def pending(self) -> int:
        """Frames queued and not read yet."""
        with self._cond:
            return len(self._queue)

    def status(self) -> SourceStatus:
        with self._cond:
            active = (
                self._last_submit is not None
                and self._clock() - self._last_submit <= self.idle_timeout_s
            )
            return self._counts.status(
                self.name,
                connected=active,
                running=self._running,
                finished=False,
                detail={
                    "queued": len(self._queue),
                    "maxsize": self.maxsize,
                    "accepted": self._accepted,
                    "producers": self._clocks.count,
                    "clamped": self._clocks.clamped,
                },
            )
