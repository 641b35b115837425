"""How the API hands frames to a source that accepts them (an ``IngestSource``).

A source accepts ingest when it has ``submit_obj(obj, where)``, which validates with the frame
codec and raises :class:`~app.device.frame_format.FrameFormatError` (naming where and what) for
a bad frame, counting it itself; the API counts it too, in ``/api/health``.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

from app.device.frame_format import FrameFormatError, Header
from app.device.ingest import Producer
from app.pipeline.skeleton import Frame

IngestError = FrameFormatError


@runtime_checkable
class IngestTarget(Protocol):
    """A source frames can be pushed into (:class:`~app.device.ingest.IngestSource`)."""

    def submit_obj(
        self,
        obj: Any,
        where: str = "frame",
        header: Header | None = None,
        producer: Producer | None = None,
    ) -> Frame:
        """Validates and queues one decoded frame; raises FrameFormatError (what and where).

        ``producer`` says who sent it (its clock and body-id prefix; None: the unnamed one)."""
        ...


def supports_ingest(source: object) -> bool:
    return isinstance(source, IngestTarget)


def submit_obj(
    source: IngestTarget,
    obj: Any,
    where: str = "frame",
    header: Header | None = None,
    producer: Producer | None = None,
) -> float:
    """Validates and queues one decoded frame object; returns its ``t`` (the producer's own).

    ``producer`` selects the time base and the body-id prefix (:mod:`app.device.ingest`).
    """
    return float(source.submit_obj(obj, where, header, producer).t)
