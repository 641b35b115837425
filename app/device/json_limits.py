"""Bounded JSON decoding for everything that arrives over the network.

A JSON document can be small and still hurt: ``[[[[...]]]]`` 100 000 levels deep makes Python's
``json`` raise RecursionError (a 500, or a WebSocket dropped without a word), and any later code
that walks or prints the value recurses just as deep. :func:`loads` therefore refuses a document
nested deeper than :data:`MAX_DEPTH` *before* decoding it, with a scan that runs at C speed:
``bytes.translate`` keeps only brackets, quotes and backslashes, a regular expression drops what
is left of string literals (so ``"a[b"`` does not count), and each pass of removing innermost
``[]``/``{}`` pairs is one level. A pointbot frame is 5 levels deep.

Decoding itself uses orjson (a few times faster than ``json``, which matters because ingest
parses megabytes a second); it refuses NaN and Infinity as JSON does. When orjson refuses a
document, ``json`` is asked for the error message, which names the line and column (or, if the
caller allows it, for the value with its NaN, which the frame validator then locates).
"""

from __future__ import annotations

import json
import re
from typing import Any

import orjson

#: The deepest nesting any request may have (a frame has 5 levels, a config patch 2 or 3).
MAX_DEPTH = 32

_STRUCTURE = bytes(range(256)).translate(None, b'[]{}"\\')
_STRING = re.compile(rb'"(?:[^"\\]|\\.)*"')
_INNERMOST = re.compile(rb"\[\]|\{\}")


class JsonLimitError(ValueError):
    """A document that is not JSON, or is nested too deeply; the message says which."""


def nesting_depth_exceeds(data: bytes, limit: int = MAX_DEPTH) -> bool:
    """Whether the JSON text ``data`` nests more than ``limit`` levels (strings not counted)."""
    skeleton = data.translate(None, _STRUCTURE)
    if len(skeleton) <= 2 * limit:  # too few brackets to nest that deep
        return False
    skeleton = _STRING.sub(b"", skeleton)
    for _ in range(limit):
        skeleton, removed = _INNERMOST.subn(b"", skeleton)
        if not skeleton or not removed:
            return False
    return bool(skeleton)


def loads(data: bytes | str, limit: int = MAX_DEPTH, *, allow_nan: bool = True) -> Any:
    """Decodes one JSON document; raises JsonLimitError (a ValueError) for bad or deep input.

    ``allow_nan`` lets ``NaN``/``Infinity`` through as floats (as Python's ``json`` does), so that
    the frame validator can say *which joint* is not finite; config patches refuse them here.
    """
    raw = data.encode("utf-8", "surrogatepass") if isinstance(data, str) else data
    if nesting_depth_exceeds(raw, limit):
        raise JsonLimitError(f"nested more than {limit} levels deep")
    try:
        return orjson.loads(raw)
    except orjson.JSONDecodeError:
        pass
    try:  # a clearer message (line and column), or NaN/Infinity when allowed
        return json.loads(raw) if allow_nan else json.loads(raw, parse_constant=_no_constant)
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise JsonLimitError(f"malformed JSON: {error}") from None
    except ValueError as error:
        raise JsonLimitError(str(error)) from None
    except RecursionError:
        raise JsonLimitError(f"nested more than {limit} levels deep") from None


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not valid JSON (numbers must be finite)")
