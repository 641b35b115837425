"""JSON in and out through orjson, with the standard library behind it for what orjson refuses.

Frames, events, WebSocket messages and recordings are JSON, and decoding and encoding them was a
fifth of a replay's time with the standard library; orjson does the same work several times
faster. Its choices differ in a few corners, so the standard library stays behind it:

- decoding: text orjson rejects (``NaN`` and ``Infinity``, which Python's json accepts, integers
  beyond 64 bits, malformed text) is decoded again by :func:`json.loads`, so callers see the
  same values and the same :class:`json.JSONDecodeError` messages as before, and the frame
  validator still names a non-finite coordinate where it is;
- encoding: output is compact (no spaces) and floats are written in their shortest form that
  reads back to the same float; values orjson cannot encode fall back to :func:`json.dumps`.
"""

from __future__ import annotations

import json
from typing import Any

import orjson

_OPTIONS = orjson.OPT_SERIALIZE_NUMPY


def loads(text: str | bytes) -> Any:
    """Decodes one JSON document; raises :class:`json.JSONDecodeError` or ``UnicodeDecodeError``."""
    try:
        return orjson.loads(text)
    except orjson.JSONDecodeError:
        return json.loads(text)


def dumps(obj: Any) -> str:
    """One compact JSON document as text."""
    try:
        return orjson.dumps(obj, option=_OPTIONS).decode()
    except TypeError:
        return json.dumps(obj, separators=(",", ":"))


def dumps_bytes(obj: Any) -> bytes:
    """:func:`dumps` as UTF-8 bytes (for files opened in binary mode and raw sockets)."""
    try:
        return orjson.dumps(obj, option=_OPTIONS)
    except TypeError:
        return json.dumps(obj, separators=(",", ":")).encode()
