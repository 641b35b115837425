"""Collision geometry and the robot's motion: exact contacts, no tunnelling, turning."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from app.robot_sim.geometry import (
    angle_diff,
    cast_rays,
    distances_to_walls,
    heading_vector,
    sweep_disk,
)
from app.robot_sim.kinematics import CONTACT_BACKOFF, Pose, move, turn_toward

# A vertical wall x = 5 from y = -2 to y = 2.
WALL = np.array([[[5.0, -2.0], [5.0, 2.0]]])


def test_heading_convention() -> None:
    assert heading_vector(0.0) == pytest.approx([0.0, 1.0])  # north = +y
    assert heading_vector(90.0) == pytest.approx([1.0, 0.0])  # east = +x
    assert angle_diff(350.0, 10.0) == pytest.approx(-20.0)
    assert angle_diff(10.0, 350.0) == pytest.approx(20.0)


def test_head_on_contact_is_exact() -> None:
    contact = sweep_disk(np.array([0.0, 0.0]), np.array([10.0, 0.0]), 1.0, WALL)
    assert contact is not None
    assert contact.fraction == pytest.approx(0.4, abs=1e-12)
    assert contact.center.tolist() == pytest.approx([4.0, 0.0], abs=1e-12)
    assert contact.point.tolist() == pytest.approx([5.0, 0.0], abs=1e-12)


def test_oblique_contact_with_the_wall_face() -> None:
    # From (0, -3) toward (8, 5): 45°; the centre touches x = 4 at y = 1.
    contact = sweep_disk(np.array([0.0, -3.0]), np.array([8.0, 8.0]), 1.0, WALL)
    assert contact is not None
    assert contact.center.tolist() == pytest.approx([4.0, 1.0], abs=1e-12)
    assert contact.point.tolist() == pytest.approx([5.0, 1.0], abs=1e-12)


def test_contact_with_a_wall_end_point() -> None:
    # The wall ends 0.6 above the path: the disk clips the end point at x = 5 - 0.8.
    wall = np.array([[[5.0, 0.6], [5.0, 10.0]]])
    contact = sweep_disk(np.array([0.0, 0.0]), np.array([10.0, 0.0]), 1.0, wall)
    assert contact is not None
    assert contact.center.tolist() == pytest.approx([4.2, 0.0], abs=1e-12)
    assert contact.point.tolist() == pytest.approx([5.0, 0.6], abs=1e-12)
    # 1.5 above the path is out of reach: no contact.
    wall = np.array([[[5.0, 1.5], [5.0, 10.0]]])
    assert sweep_disk(np.array([0.0, 0.0]), np.array([10.0, 0.0]), 1.0, wall) is None


def test_no_tunnelling_at_any_speed() -> None:
    """One huge step through a thin wall still stops at the wall's face."""
    for length in (4.01, 100.0, 1e6):
        contact = sweep_disk(np.array([0.0, 0.0]), np.array([length, 0.0]), 1.0, WALL)
        assert contact is not None
        assert contact.center[0] == pytest.approx(4.0, abs=1e-9)
    assert sweep_disk(np.array([0.0, 0.0]), np.array([3.99, 0.0]), 1.0, WALL) is None


def test_first_of_several_walls_wins() -> None:
    walls = np.array([[[8.0, -2.0], [8.0, 2.0]], [[5.0, -2.0], [5.0, 2.0]]])
    contact = sweep_disk(np.array([0.0, 0.0]), np.array([20.0, 0.0]), 1.0, walls)
    assert contact is not None and contact.wall == 1
    assert contact.center[0] == pytest.approx(4.0)


def test_touching_disk_can_back_away_but_not_push_in() -> None:
    at_wall = np.array([4.0, 0.0])
    assert sweep_disk(at_wall, np.array([-1.0, 0.0]), 1.0, WALL) is None
    assert sweep_disk(at_wall, np.array([0.0, 1.0]), 1.0, WALL) is None  # along the face
    pushing = sweep_disk(at_wall, np.array([1.0, 0.0]), 1.0, WALL)
    assert pushing is not None and pushing.fraction == 0.0


def test_rays() -> None:
    headings = np.array([90.0, 0.0, 270.0, 45.0, 70.0])
    ranges = cast_rays(np.array([0.0, 0.0]), headings, WALL, 50.0)
    # 45° passes above the wall's end (y = 5 > 2); 70° hits it at y = 5 / tan 70° = 1.82.
    expected = [5.0, 50.0, 50.0, 50.0, 5.0 / math.sin(math.radians(70.0))]
    assert ranges.tolist() == pytest.approx(expected, abs=1e-12)


def test_move_stops_exactly_at_the_wall() -> None:
    result = move(Pose(0.0, 0.0, 90.0), 90.0, 10.0, 1.0, WALL, 1.0, 360.0)
    assert result.contact is not None
    assert result.pose.x == pytest.approx(4.0 - CONTACT_BACKOFF, abs=1e-12)
    assert result.pose.speed == 0.0
    assert result.distance == pytest.approx(4.0, abs=1e-8)
    free = move(Pose(0.0, 0.0, 90.0), 90.0, 2.0, 0.5, WALL, 1.0, 360.0)
    assert free.contact is None and free.pose.x == pytest.approx(1.0) and free.pose.speed == 2.0


def test_turn_rate_limits_rotation_and_the_robot_turns_before_driving() -> None:
    assert turn_toward(0.0, 90.0, 30.0) == 30.0
    assert turn_toward(10.0, 350.0, 30.0) == 350.0
    assert turn_toward(350.0, 90.0, 30.0) == 20.0
    # 90° at 180°/s in 0.1 s steps: rotate in place for 4 steps (72°), then drive east.
    pose = Pose(0.0, 0.0, 0.0)
    walls = np.zeros((0, 2, 2))
    for _ in range(4):
        pose = move(pose, 90.0, 1.0, 0.1, walls, 1.0, 180.0).pose
        assert (pose.x, pose.y) == (0.0, 0.0)
    assert pose.heading_deg == pytest.approx(72.0)
    # The last 18° take 0.1 s of a 0.3 s step: it drives the other 0.2 s.
    pose = move(pose, 90.0, 1.0, 0.3, walls, 1.0, 180.0).pose
    assert pose.heading_deg == 90.0 and pose.x == pytest.approx(0.2)
    assert pose.y == pytest.approx(0.0, abs=1e-15)
    # With a tolerance it drives the arc once within it.
    arc = move(Pose(0.0, 0.0, 80.0), 90.0, 1.0, 0.01, walls, 1.0, 100.0, 20.0).pose
    assert arc.heading_deg == pytest.approx(81.0) and arc.x > 0.0


coordinate = st.floats(-20.0, 20.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(
    a=st.tuples(coordinate, coordinate),
    b=st.tuples(coordinate, coordinate),
    start=st.tuples(coordinate, coordinate),
    motion=st.tuples(st.floats(-200.0, 200.0), st.floats(-200.0, 200.0)),
    radius=st.floats(0.1, 3.0),
)
def test_sweep_never_passes_through_a_wall(a, b, start, motion, radius) -> None:
    """Property: the disk's centre stays at least ``radius`` from the wall up to the contact,
    and at the contact it is exactly ``radius`` away from the reported point."""
    wall = np.array([[a, b]], dtype=float)
    start_arr, motion_arr = np.array(start), np.array(motion)
    assume(np.hypot(*(wall[0, 1] - wall[0, 0])) > 1e-3)
    assume(distances_to_walls(start_arr, wall)[0] > radius + 1e-6)
    contact = sweep_disk(start_arr, motion_arr, radius, wall)
    end = 1.0 if contact is None else contact.fraction
    points = start_arr + np.linspace(0.0, end, 2000)[:, None] * motion_arr
    ab = wall[0, 1] - wall[0, 0]
    u = np.clip((points - wall[0, 0]) @ ab / (ab @ ab), 0.0, 1.0)
    gaps = np.hypot(*(points - wall[0, 0] - u[:, None] * ab).T)
    assert gaps.min() >= radius - 1e-7
    if contact is not None:
        assert np.hypot(*(contact.center - contact.point)) == pytest.approx(radius, abs=1e-7)
        assert distances_to_walls(contact.center, wall)[0] == pytest.approx(radius, abs=1e-7)
