"""What a recognised pointing gesture is, and what a frame did to it.

:class:`Gesture` is the detector's live, mutable record of one gesture (its direction and speed
follow the arm); :class:`Transition` tells the recognizer that a frame started, meaningfully
moved or ended it, which is what becomes an event.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from app.pipeline.arm import Side
from app.pipeline.geometry import compass_label


@dataclass(slots=True)
class Gesture:
    """A recognised, live pointing gesture."""

    arm: Side
    started_t: float
    detection_s: float
    direction: tuple[float, float]
    heading_deg: float
    speed: float
    elevation_deg: float = 0.0
    """The arm's angle above the horizontal (levelled), degrees."""
    ray_origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Where the pointing ray starts, in sensor (camera) space."""
    ray_direction: tuple[float, float, float] = (0.0, 0.0, 1.0)
    """The pointing ray's unit vector, in sensor (camera) space."""
    emitted_heading_deg: float = 0.0
    emitted_speed: float = 0.0

    @property
    def compass(self) -> str:
        return compass_label(self.heading_deg)


@dataclass(slots=True)
class Transition:
    """What a frame did to the gesture: it started, moved meaningfully, or ended."""

    kind: Literal["started", "updated", "ended"]
    gesture: Gesture
    reason: str = ""
