"""How a hand arrived in its held pose: the temporal cue that tells pointing from pushing.

At one instant, an extended, still arm held toward the sensor looks the same whether its owner
points, pushes a door, has just thrown something or pauses between two actions: on 37 minutes of
real everyday recordings such arms, held ≥ 1 s, fooled every instant-geometry criterion. What
differs is the way there:

- a **pointing** arm swings up from below, nearly straight, about the shoulder (on the real NTU
  pointing clips its extension stays at 0.95–1.0 while it rises by 60–100°);
- a **push** (and a pull, a reach to take something, an object shown on the palm) unfolds a
  bent arm: the hand travels forward along the arm from the chest, so the arm's extension grows
  from a half or less;
- a **throw** arrives from above or behind, not from below.

:class:`ArmHistory` keeps the last few seconds of one arm's elevation and length;
:func:`rise_extension` walks it back from the present and answers: did the arm come from at least
``rise_deg`` lower, and how straight was it on the way (the smallest
its extension) until it got there?
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field


@dataclass(slots=True)
class ArmHistory:
    """``(t, elevation_deg, extension)`` of one arm over the last ``keep_s`` seconds."""

    keep_s: float = 3.0
    samples: deque[tuple[float, float, float]] = field(default_factory=deque)

    def add(self, t: float, elevation_deg: float, extension: float) -> None:
        samples = self.samples
        samples.append((t, elevation_deg, extension))
        horizon = t - self.keep_s
        while samples[0][0] < horizon:
            samples.popleft()

    def clear(self) -> None:
        self.samples.clear()


def rise_extension(
    history: ArmHistory, hold_since: float, window_s: float, elevation_deg: float, rise_deg: float
) -> float | None:
    """The straightness of the arm's rise into its pose, or ``None`` if it did not rise.

    Walks back from the newest sample to ``window_s`` before ``hold_since``. Returns the
    smallest extension (shoulder→hand over the arm's length along its bones; 1 is straight) seen
    until the arm was ``rise_deg`` below ``elevation_deg``; ``None`` when it never was that low
    in the window (the hand came from level or from above). Extension rather than the
    shoulder→hand distance: the sensor's estimate of a moving arm's length wobbles by a third on
    real recordings, while the ratio of the straight line to the bones stays at 0.98–1.0 for a
    straight arm.

    An arm with no history before its hold (first seen already in the pose: the sensor just
    acquired the person) has no arrival to judge; it gets 1.0, the benefit of the doubt.
    """
    samples = history.samples
    if not samples or samples[0][0] >= hold_since:
        return 1.0
    since_t = hold_since - window_s
    target = elevation_deg - rise_deg
    smallest = 1.0
    for t, elevation, extension in reversed(samples):
        if t < since_t:
            return None
        if extension < smallest:
            smallest = extension
        if elevation <= target:
            return smallest
    return None
