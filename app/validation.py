"""One way to describe a pydantic validation error, for the API, the CLI and the GUI alike.

A config patch that fails validation names each wrong field once, by its dotted path
(``detection.hold_s``), with pydantic's message: the REST API returns the list, the CLI and the
GUI show the joined message.
"""

from __future__ import annotations

import json
from typing import Any, TypedDict

from pydantic import ValidationError


class FieldProblem(TypedDict):
    """One wrong field: where, what, and the offending input when it is JSON."""

    field: str
    message: str
    input: Any


def field_problems(error: ValidationError) -> list[FieldProblem]:
    """One problem per field (a union's members would otherwise each report the same field)."""
    problems: list[FieldProblem] = []
    for item in error.errors():
        field = field_path(item["loc"])
        if any(p["field"] == field for p in problems):
            continue
        value = item.get("input")
        problems.append(
            {"field": field, "message": item["msg"], "input": value if _jsonable(value) else None}
        )
    return problems


def validation_message(error: ValidationError) -> str:
    """``"detection.hold_s: Input should be greater than 0; ..."``."""
    return "; ".join(f"{p['field']}: {p['message']}" for p in field_problems(error))


def field_path(loc: tuple[Any, ...]) -> str:
    """A dotted field name from a pydantic error location, without union-member tags."""
    parts = [str(p) for p in loc if not (isinstance(p, str) and ("[" in p or "(" in p))]
    return ".".join(parts) or "(root)"


def _jsonable(value: Any) -> bool:
    try:
        json.dumps(value, allow_nan=False)
    except (TypeError, ValueError, RecursionError):  # (deep input is not echoed back)
        return False
    return True
