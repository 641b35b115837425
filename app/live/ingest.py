"""How the API hands frames to a source that accepts them (an ``IngestSource``).

A source accepts ingest when it has ``submit_obj(obj, where)``, which validates with the frame
codec and raises :class:`~app.device.frame_format.FrameFormatError` (naming where and what) for
a bad frame, counting it itself; the API counts it too, in ``/api/health``.
"""

from __future__ import annotations

from typing import Any

from app.device.frame_format import FrameFormatError, Header

IngestError = FrameFormatError


def supports_ingest(source: Any) -> bool:
    return callable(getattr(source, "submit_obj", None))


def submit_obj(
    source: Any,
    obj: Any,
    where: str = "frame",
    header: Header | None = None,
    producer: Any = None,
) -> float:
    """Validates and queues one decoded frame object; returns its ``t`` (the producer's own).

    ``producer`` (an :class:`~app.device.ingest.Producer`) selects the time base and body-id
    prefix; sources without producers are called as before.
    """
    if producer is not None:
        frame = source.submit_obj(obj, where, header, producer)
    elif header is not None:
        frame = source.submit_obj(obj, where, header)
    else:
        frame = source.submit_obj(obj, where)
    return float(frame.t)
