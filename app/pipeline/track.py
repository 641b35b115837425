"""What the recognizer remembers of each body between frames, and the checks across bodies.

A :class:`BodyTrack` holds one body id's filter, detector and latest (levelled) joints;
:func:`touching_hands` is the contact check between tracks (a handshake, handing something over
is not pointing).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from app.detection_config import DetectionConfig
from app.pipeline.contacts import hands_touching
from app.pipeline.gesture_events import gesture_view
from app.pipeline.one_euro import OneEuroFilter
from app.pipeline.pointing import PointingDetector, Side
from app.pipeline.skeleton import Joint
from app.pipeline.views import BodyView

_HAND: dict[Side, int] = {"left": int(Joint.HandLeft), "right": int(Joint.HandRight)}
_NO_SIDES: frozenset[Side] = frozenset()


@dataclass(slots=True)
class BodyTrack:
    """What the recognizer remembers of one body id between frames."""

    id: str
    first_seen_t: float
    last_seen_t: float
    detector: PointingDetector = field(default_factory=PointingDetector)
    filter: OneEuroFilter | None = None
    joints: np.ndarray | None = None
    """The joints the detector saw last (filtered when the filter is on)."""
    tracking: np.ndarray | None = None
    rows: list[list[float]] = field(default_factory=list)
    """The first ``ROW_JOINTS`` of ``joints`` (levelled) as Python lists, for the detector's
    scalar arithmetic."""
    states: list[int] = field(default_factory=list)
    rejected: str | None = None
    """Why the skeleton is not a plausible person (``None``: it is)."""
    lost_reported: bool = False

    def view(self, is_operator: bool, latest_t: float | None, hold_s: float) -> BodyView:
        """A read-only snapshot for views (requires joints and tracking)."""
        assert self.joints is not None and self.tracking is not None
        detector = self.detector
        return BodyView(
            id=self.id,
            joints=self.joints,
            tracking=self.tracking,
            rejected=self.rejected,
            is_operator=is_operator,
            phase=detector.phase,
            hold_progress=detector.hold_progress(self.last_seen_t, hold_s),
            shoulder_y={s: r.shoulder_y for s, r in detector.readings.items()},
            gesture=gesture_view(detector.gesture) if detector.gesture is not None else None,
            stale=self.last_seen_t != latest_t,
        )


def touching_hands(
    tracks: Sequence[BodyTrack], stacked: np.ndarray, det: DetectionConfig
) -> dict[str, frozenset[Side]]:
    """Which hands of each plausible body touch another plausible body.

    ``stacked`` is the frame's joints of every track, in order (used as is when every track is a
    plausible person, the usual case).
    """
    # A contact only matters to a hand that could start a gesture now (in the band, shaped
    # like pointing, its body not pointing already); most frames have none. One pass finds the
    # candidate hands and whether every track is a plausible person (the usual case).
    owners: list[int] = []
    sides: list[Side] = []
    hands: list[int] = []
    everyone = True
    for i, tr in enumerate(tracks):
        if tr.rejected is not None or tr.joints is None:
            everyone = False
        elif tr.detector.startable:
            for side in tr.detector.startable:
                owners.append(i)
                sides.append(side)
                hands.append(_HAND[side])
    if not owners:
        return {}
    people: Sequence[BodyTrack] = tracks
    joints: Sequence[np.ndarray] | np.ndarray = stacked
    if not everyone:
        kept = [i for i, tr in enumerate(tracks) if tr.rejected is None and tr.joints is not None]
        position = {i: k for k, i in enumerate(kept)}  # track index -> index among people
        owners = [position[i] for i in owners]
        people = [tracks[i] for i in kept]
        joints = [tr.joints for tr in people if tr.joints is not None]
    if len(people) < 2:
        return {}
    hits = hands_touching(joints, owners, hands, det.contact_distance_m)
    contacts: dict[str, frozenset[Side]] = {}
    for owner, side, hit in zip(owners, sides, hits, strict=True):
        if hit:
            body_id = people[owner].id
            contacts[body_id] = contacts.get(body_id, _NO_SIDES).union((side,))
    return contacts
