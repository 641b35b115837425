"""One arm's hold: the state a pointing pose builds up while it is held, before it counts."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(slots=True)
class ArmHold:
    """One arm's hold in progress: since when it has been in the band, held and vetoed, and
    the sums of its directions that give the gesture's first direction."""

    band_since: float | None = None
    hold_since: float | None = None
    vetoed_since: float | None = None
    sum_x: float = 0.0
    sum_z: float = 0.0
    late_x: float = 0.0
    late_z: float = 0.0
    """Sum of the directions over the hold's last moments: the gesture's start."""
    frames: int = 0
    tracked_frames: int = 0
    rose: bool | None = None
    """Whether the arm swung up into this pose (None: not judged yet)."""

    def clear(self) -> None:
        self.band_since = self.hold_since = self.vetoed_since = None
        self.rose = None

    def start(self, t: float, direction: tuple[float, float]) -> None:
        self.hold_since = t
        self.vetoed_since = None
        self.sum_x, self.sum_z = direction
        self.late_x = self.late_z = 0.0
        self.frames = self.tracked_frames = 0
