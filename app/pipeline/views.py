"""What the recognizer shows of itself: read-only snapshots for views (the scene, ``/api/state``).

:meth:`app.pipeline.recognizer.Recognizer.state` builds them on demand, so they cost nothing
when nobody looks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.pipeline.events import PointingGesture


@dataclass(frozen=True, slots=True)
class BodyView:
    """A read-only snapshot of one body for views (the viser scene, ``GET /api/state``)."""

    id: str
    joints: np.ndarray
    tracking: np.ndarray
    rejected: str | None
    is_operator: bool
    phase: str
    hold_progress: float
    shoulder_y: dict[str, float]
    gesture: PointingGesture | None
    stale: bool
    """True when this body was not in the latest frame (kept during the lost timeout)."""


@dataclass(frozen=True, slots=True)
class RecognizerState:
    t: float | None
    operator_id: str | None
    bodies: tuple[BodyView, ...]
    gesture: PointingGesture | None
    """The operator's live gesture (with its ``body_id``), or ``None``."""
