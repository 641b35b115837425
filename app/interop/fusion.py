"""One person seen by several sensors is one body: association and fusion in the level frame.

Every sensor's bodies arrive in its own camera space with its own ids; the hub brings them into
the level frame (:func:`app.pipeline.map_frame.SensorPose.to_level`) and associates them by where
they stand: the torso centre (the midpoint of SpineBase and SpineShoulder) on the floor.

- A (sensor, body id) pair keeps the person it was given while its torso stays within
  ``merge_distance_m`` of that person's other views, so an id never flips between people who
  pass close by each other for a frame.
- A new pair joins the nearest person within ``merge_distance_m`` that this sensor does not
  already see; else a person lost within the last ``REUSE_S`` seconds at that spot; else it is
  a new person (``p1``, ``p2``, ...).
- Two people whose views come from different sensors and whose torsos are within
  ``merge_distance_m`` are merged (the older id stays), which heals a late association.

Fusion averages each joint over the views that track it best (tracked beats inferred; a view
that does not see a joint does not vote), so an arm occluded from one sensor is taken from the
other.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from app.pipeline.skeleton import Body, Joint

#: A person unseen for less than this (s) gets its id back when someone appears at its spot.
REUSE_S = 2.0


@dataclass(frozen=True, slots=True)
class View:
    """One sensor's body in the level frame."""

    sensor_id: str
    body_id: str
    joints: np.ndarray
    tracking: np.ndarray

    @property
    def key(self) -> tuple[str, str]:
        return self.sensor_id, self.body_id

    def floor_xz(self) -> tuple[float, float] | None:
        torso = (self.joints[int(Joint.SpineBase)] + self.joints[int(Joint.SpineShoulder)]) / 2
        if not np.all(np.isfinite(torso)):
            finite = self.joints[np.all(np.isfinite(self.joints), axis=1)]
            if len(finite) == 0:
                return None
            torso = finite.mean(axis=0)
        return float(torso[0]), float(torso[2])


@dataclass(slots=True)
class _Person:
    id: str
    number: int
    views: list[View] = field(default_factory=list)

    def centre(self) -> tuple[float, float] | None:
        points = [p for p in (v.floor_xz() for v in self.views) if p is not None]
        if not points:
            return None
        return sum(p[0] for p in points) / len(points), sum(p[1] for p in points) / len(points)

    def sensors(self) -> set[str]:
        return {v.sensor_id for v in self.views}


def _distance(a: tuple[float, float] | None, b: tuple[float, float] | None) -> float:
    if a is None or b is None:
        return math.inf
    return math.hypot(a[0] - b[0], a[1] - b[1])


class Associator:
    """Keeps person ids across frames and sensors (see the module docstring)."""

    def __init__(self, merge_distance_m: float = 0.5) -> None:
        self.merge_distance_m = merge_distance_m
        self._assigned: dict[tuple[str, str], str] = {}
        self._last_seen: dict[str, tuple[tuple[float, float], float]] = {}
        self._numbers = itertools.count(1)
        self._number_of: dict[str, int] = {}

    def fuse(self, views: list[View], now: float) -> tuple[Body, ...]:
        """The fused bodies of one moment, one per person, ordered by person id."""
        people = self._associate(views, now)
        bodies = [fuse_views(person.id, person.views) for person in people if person.views]
        return tuple(bodies)

    def _new_person(self, person_id: str | None = None) -> _Person:
        if person_id is None:
            number = next(self._numbers)
            person_id = f"p{number}"
            self._number_of[person_id] = number
        return _Person(person_id, self._number_of.get(person_id, 0))

    def _associate(self, views: list[View], now: float) -> list[_Person]:
        limit = self.merge_distance_m
        people: dict[str, _Person] = {}
        fresh: list[View] = []
        for view in views:
            person_id = self._assigned.get(view.key)
            if person_id is None:
                fresh.append(view)
                continue
            people.setdefault(person_id, self._new_person(person_id)).views.append(view)
        # A kept view that wandered away from its person's other views starts afresh.
        for person in list(people.values()):
            if len(person.views) < 2:
                continue
            for view in list(person.views):
                others = _Person(
                    person.id, person.number, [v for v in person.views if v is not view]
                )
                if _distance(view.floor_xz(), others.centre()) > 2 * limit:
                    person.views.remove(view)
                    fresh.append(view)
        for view in fresh:
            spot = view.floor_xz()
            candidates = [
                p for p in people.values() if view.sensor_id not in p.sensors() and p.views
            ]
            best = min(candidates, key=lambda p: _distance(spot, p.centre()), default=None)
            if best is not None and _distance(spot, best.centre()) <= limit:
                best.views.append(view)
                continue
            lost = [
                (pid, pos)
                for pid, (pos, t) in self._last_seen.items()
                if pid not in people and now - t <= REUSE_S
            ]
            pid = min(lost, key=lambda item: _distance(spot, item[1]), default=(None, None))[0]
            if pid is not None and _distance(spot, self._last_seen[pid][0]) <= limit:
                people[pid] = self._new_person(pid)
                people[pid].views.append(view)
            else:
                person = self._new_person()
                person.views.append(view)
                people[person.id] = person
        self._merge_close(people)
        self._assigned = {v.key: p.id for p in people.values() for v in p.views}
        for person in people.values():
            centre = person.centre()
            if centre is not None:
                self._last_seen[person.id] = (centre, now)
        for pid in [pid for pid, (_, t) in self._last_seen.items() if now - t > REUSE_S]:
            del self._last_seen[pid]
        return sorted(people.values(), key=lambda p: p.number)

    def _merge_close(self, people: dict[str, _Person]) -> None:
        merged = True
        while merged:
            merged = False
            ordered = sorted(people.values(), key=lambda p: p.number)
            for a, b in itertools.combinations(ordered, 2):
                if a.sensors() & b.sensors():
                    continue
                if _distance(a.centre(), b.centre()) <= self.merge_distance_m:
                    a.views.extend(b.views)
                    del people[b.id]
                    merged = True
                    break


def fuse_views(person_id: str, views: list[View]) -> Body:
    """One body from several views: per joint, the mean over the best-tracking views."""
    if len(views) == 1:
        return Body.from_arrays(person_id, views[0].joints, views[0].tracking)
    joints = np.stack([v.joints for v in views])  # (V, 25, 3)
    tracking = np.stack([v.tracking for v in views]).astype(np.int64)  # (V, 25)
    visible = np.all(np.isfinite(joints), axis=2)
    tracking = np.where(visible, tracking, -1)
    best = tracking.max(axis=0)  # (25,)
    use = (tracking == best[None]) & visible
    weights = use.astype(np.float64)
    count = weights.sum(axis=0)
    total = np.nansum(np.where(use[..., None], joints, 0.0), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        fused = total / count[:, None]
    fused[count == 0] = np.nan
    return Body.from_arrays(person_id, fused, np.maximum(best, 0))
