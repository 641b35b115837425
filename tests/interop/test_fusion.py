"""Association and fusion of several sensors' views of people (no network)."""

from __future__ import annotations

import numpy as np
import pytest

from app.interop.fusion import Associator, View, fuse_views
from app.interop.synthetic_site import SitePerson
from app.pipeline.skeleton import INFERRED, NUM_JOINTS, TRACKED, Joint


def _view(sensor: str, body: str, east: float, north: float, jitter: float = 0.0) -> View:
    joints = SitePerson("x", east, north).level_joints(0.0) + jitter
    return View(sensor, body, joints, np.full(NUM_JOINTS, TRACKED, np.int8))


def test_one_person_seen_twice_is_one_body_with_a_sticky_id() -> None:
    assoc = Associator(0.5)
    bodies = assoc.fuse([_view("a", "7", 1.0, 2.0), _view("b", "42", 1.0, 2.0, 0.05)], now=0.0)
    assert [b.id for b in bodies] == ["p1"]
    # Sensor a alone, then b alone, then both: still p1 throughout.
    assert [b.id for b in assoc.fuse([_view("a", "7", 1.0, 2.0)], 0.1)] == ["p1"]
    assert [b.id for b in assoc.fuse([_view("b", "42", 1.1, 2.0)], 0.2)] == ["p1"]
    both = assoc.fuse([_view("a", "7", 1.0, 2.0), _view("b", "42", 1.0, 2.0)], 0.3)
    assert [b.id for b in both] == ["p1"]


def test_two_people_stay_apart_and_a_late_pair_merges() -> None:
    assoc = Associator(0.5)
    bodies = assoc.fuse(
        [_view("a", "1", 0.0, 0.0), _view("a", "2", 1.5, 0.0), _view("b", "9", 1.5, 0.1)], 0.0
    )
    assert [b.id for b in bodies] == ["p1", "p2"]
    assert bodies[1].joints == pytest.approx(
        (_view("a", "2", 1.5, 0.0).joints + _view("b", "9", 1.5, 0.1).joints) / 2
    )
    # A third sensor first sees p1 from 0.9 m away (a new person), then closer: merged back.
    assoc.fuse([_view("a", "1", 0.0, 0.0), _view("c", "5", 0.9, 0.0)], 0.1)
    merged = assoc.fuse([_view("a", "1", 0.0, 0.0), _view("c", "5", 0.2, 0.0)], 0.2)
    assert [b.id for b in merged] == ["p1"]


def test_fusion_prefers_tracked_joints_and_fills_occlusions() -> None:
    a, b = _view("a", "1", 0.0, 0.0), _view("b", "2", 0.0, 0.0, 0.1)
    hand = int(Joint.HandRight)
    a.joints[hand] = np.nan  # hidden from a
    b.tracking[int(Joint.Head)] = INFERRED  # b only guesses the head
    fused = fuse_views("p1", [a, b])
    assert fused.joints[hand] == pytest.approx(b.joints[hand])
    assert fused.joints[int(Joint.Head)] == pytest.approx(a.joints[int(Joint.Head)])
    spine = int(Joint.SpineMid)
    assert fused.joints[spine] == pytest.approx((a.joints[spine] + b.joints[spine]) / 2)
    assert fused.tracking[hand] == TRACKED
