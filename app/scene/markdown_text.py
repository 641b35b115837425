"""Text from outside (body ids, file names, reasons) made safe for viser's markdown panels.

A body id is whatever a producer sent, up to 64 characters: ``<img src=x onerror=...>`` or
``**[click](http://...)**`` must show as those characters, not become HTML or a link in the
operator's browser. :func:`md_text` turns HTML's special characters into entities and puts a
backslash before every markdown punctuation character.
"""

from __future__ import annotations

import math
import re

from app.live.bus import EventRecord
from app.pipeline.events import ConfigChanged, OperatorChanged, PointingEnded, PointingEvent

_HTML = {"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;"}
_MARKDOWN = re.compile(r"([\\`*_{}\[\]()#+\-.!|~])")


def md_text(value: object) -> str:
    """``value`` as literal text inside markdown (one line: newlines become spaces)."""
    text = str(value).replace("\r", " ").replace("\n", " ")
    text = _MARKDOWN.sub(r"\\\1", text)
    return "".join(_HTML.get(c, c) for c in text)


def event_line(record: EventRecord) -> str:
    """One line of the GUI's event log, every outside value escaped."""
    event = record.event
    t = event.t
    when = f"{t:7.2f}" if isinstance(t, float) and math.isfinite(t) else "      –"
    extra = ""
    if isinstance(event, PointingEvent):
        extra = f" {md_text(event.body_id)} {event.compass} {event.heading_deg:.0f}°"
        if isinstance(event, PointingEnded):
            extra += f" ({md_text(event.reason)})"
    elif isinstance(event, OperatorChanged):
        extra = f" → {md_text(event.body_id)}"
    elif isinstance(event, ConfigChanged):
        extra = f" ({md_text(event.origin)})"
    return f"`#{record.id} {when}` {event.type}{extra}"
