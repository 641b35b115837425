"""What a recognised pointing gesture is, and what a frame did to it.

:class:`Gesture` is the detector's live, mutable record of one gesture (its direction and speed
follow the arm); :class:`Transition` tells the recognizer that a frame started, meaningfully
moved or ended it, which is what becomes an event.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from app.pipeline.arm import ArmReading, Rotation, Side, rotate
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
    emitted_heading_deg: float = 0.0
    emitted_speed: float = 0.0
    aimed: ArmReading | None = None
    """The arm reading the gesture last took its aim from. Every body's live gesture follows
    its arm in every frame, but only the operator's becomes an event: the 3D ray is worked out
    from this reading when someone asks for it."""
    to_sensor: Rotation = None
    """Turns ``aimed``'s levelled vectors back into sensor space (``None``: they are in it)."""

    @property
    def compass(self) -> str:
        return compass_label(self.heading_deg)

    def aim(self, reading: ArmReading, to_sensor: Rotation) -> None:
        """Follows the arm: its elevation now, its ray on demand. ``reading`` has a floor
        direction, so its ray (the same start → hand line) has a length."""
        self.elevation_deg = reading.elevation_deg
        self.aimed, self.to_sensor = reading, to_sensor

    @property
    def ray_origin(self) -> tuple[float, float, float]:
        """Where the pointing ray starts, in sensor (camera) space."""
        origin = self.aimed.ray_origin if self.aimed is not None else None
        return (0.0, 0.0, 0.0) if origin is None else rotate(self.to_sensor, origin)

    @property
    def ray_direction(self) -> tuple[float, float, float]:
        """The pointing ray's unit vector, in sensor (camera) space."""
        direction = self.aimed.ray_direction if self.aimed is not None else None
        return (0.0, 0.0, 1.0) if direction is None else rotate(self.to_sensor, direction)


@dataclass(slots=True)
class Transition:
    """What a frame did to the gesture: it started, moved meaningfully, or ended."""

    kind: Literal["started", "updated", "ended"]
    gesture: Gesture
    reason: str = ""
