"""Both controllers on scripted command sequences (no operator, no recognizer)."""

from __future__ import annotations

import numpy as np
import pytest

from app.config import RobotConfig
from app.robot_sim.geometry import distances_to_walls, vector_heading
from app.robot_sim.map import load_map, parse_map
from app.robot_sim.simulation import Simulation

DT = 1.0 / 30.0


@pytest.fixture(scope="module")
def hallway():
    return load_map("hallway")


def corridor_headings(hallway) -> list[float]:
    return [vector_heading(b - a) for a, b in zip(hallway.path[:-1], hallway.path[1:], strict=True)]


def run_feedback(hallway, headings, speed=3.0, limit_s=200.0, on_step=None):
    """Commands the first heading, then the next one each time the robot waits."""
    sim = Simulation(hallway, RobotConfig(), controller="feedback")
    waits, min_gap = [], np.inf
    sim.command(headings[0], speed)
    leg = 0
    while not sim.done and sim.t < limit_s:
        for notice in sim.step(DT):
            if notice["type"] == "waiting":
                waits.append(sim.pose.position.copy())
                leg += 1
                if leg < len(headings):
                    sim.command(headings[leg], speed)
        min_gap = min(min_gap, distances_to_walls(sim.pose.position, hallway.walls).min())
        if on_step is not None:
            on_step(sim)
    return sim, waits, min_gap - sim.config.radius


def test_feedback_waits_exactly_at_every_corner_and_finishes(hallway) -> None:
    sim, waits, gap = run_feedback(hallway, corridor_headings(hallway))
    assert sim.goal_reached and sim.wall_hits == 0
    assert len(waits) == 10
    for stop, corner in zip(waits, hallway.corners, strict=True):
        assert stop == pytest.approx(corner, abs=1e-6)
    assert gap >= 1.5 - 1e-9  # it kept to the centre line all the way
    assert sim.metrics()["commands"] == 11


def test_feedback_tolerates_large_pointing_errors(hallway) -> None:
    """Every command 20° off, alternating sides: same corridors, no wall touched."""
    errors = [20.0 if i % 2 else -20.0 for i in range(11)]
    headings = [h + e for h, e in zip(corridor_headings(hallway), errors, strict=True)]
    sim, waits, gap = run_feedback(hallway, headings)
    assert sim.goal_reached and sim.wall_hits == 0 and len(waits) == 10
    assert gap > 1.0


def test_feedback_takes_a_choice_made_ahead_of_the_corner_without_stopping(hallway) -> None:
    sim = Simulation(hallway, RobotConfig(), controller="feedback")
    sim.command(90.0, 3.0)
    notices = []
    for _ in range(90):  # 3 s: mid-corridor
        notices += sim.step(DT)
    assert sim.pose.x == pytest.approx(5.0 + 3.0 * 3.0, abs=1e-6)
    sim.command(0.0, 3.0)  # north: no such corridor here, so it is kept for the junction
    assert sim.controller.state()["axis_deg"] == pytest.approx(90.0)
    for _ in range(200):
        notices += sim.step(DT)
    assert not any(n["type"] == "waiting" for n in notices)
    assert sim.pose.x == pytest.approx(29.0, abs=1e-6) and sim.pose.y > 8.0
    assert sim.pose.heading_deg == pytest.approx(0.0) and sim.pose.speed == 3.0
    assert sim.controller.state()["axis_deg"] == pytest.approx(0.0, abs=1e-6)


def test_feedback_waits_when_pointed_at_a_wall(hallway) -> None:
    sim = Simulation(hallway, RobotConfig(), controller="feedback")
    sim.command(0.0, 3.0)  # north from the start: a wall
    for _ in range(60):
        sim.step(DT)
    assert (sim.pose.x, sim.pose.y) == (5.0, 5.0)
    assert sim.controller.state()["mode"] == "waiting" and sim.wall_hits == 0
    sim.command(100.0, 3.0)  # roughly east: the corridor
    for _ in range(60):
        sim.step(DT)
    assert sim.pose.x > 6.0 and sim.pose.y == pytest.approx(5.0, abs=1e-6)


def test_feedback_turns_back_when_pointed_behind(hallway) -> None:
    sim = Simulation(hallway, RobotConfig(), controller="feedback")
    sim.command(90.0, 3.0)
    for _ in range(150):
        sim.step(DT)
    x = sim.pose.x
    sim.command(270.0, 3.0)
    for _ in range(60):
        sim.step(DT)
    assert sim.pose.x < x and sim.wall_hits == 0
    assert sim.controller.state()["axis_deg"] == pytest.approx(270.0, abs=1e-6)


def test_feedback_slows_into_the_corner_and_keeps_its_speed_between(hallway) -> None:
    speeds: list[float] = []
    run_feedback(
        hallway,
        corridor_headings(hallway)[:2],
        limit_s=30.0,
        on_step=lambda s: speeds.append(s.pose.speed),
    )
    assert max(speeds) == pytest.approx(3.0)
    # Braking at 4 px/s² from 3 px/s ends in the corner cell: the last speeds fall to zero.
    first_stop = speeds.index(0.0, 5)
    assert speeds[first_stop - 1] < 0.5 and speeds[first_stop - 20] < 3.0


def test_feedback_fail_safe_stop(hallway) -> None:
    sim = Simulation(hallway, RobotConfig(), controller="feedback")
    sim.command(90.0, 3.0)
    for _ in range(30):
        sim.step(DT)
    sim.apply_event({"type": "tracking_lost", "t": 1.0, "body_id": "1", "reason": "unseen"})
    x = sim.pose.x
    for _ in range(30):
        sim.step(DT)
    assert sim.pose.x == x and sim.controller.state()["mode"] == "idle"


def test_open_loop_hits_walls_with_a_small_error(hallway) -> None:
    """The paper's problem: 5° off over the 24 px first corridor drifts 1.5 px into the wall."""
    sim = Simulation(hallway, RobotConfig(), controller="open-loop")
    sim.command(95.0, 3.0)
    notices = []
    for _ in range(300):
        notices += sim.step(DT)
    hits = [n for n in notices if n["type"] == "wall_hit"]
    assert len(hits) == 1
    # The centre reaches y = 2 + 1.5 = 3.5 after 1.5 / tan 5° = 17.1 px east of the start.
    assert hits[0]["center"] == pytest.approx([5.0 + 1.5 / np.tan(np.radians(5.0)), 3.5])
    assert hits[0]["point"][1] == pytest.approx(2.0)
    feedback, _, _ = run_feedback(hallway, [95.0], limit_s=10.0)
    assert feedback.wall_hits == 0


def test_feedback_works_on_another_map() -> None:
    """A square loop with a wider corridor: the controller knows nothing of the hallway."""
    loop = parse_map({"corridor_width": 8.0, "path": [[0, 0], [30, 0], [30, 30], [0, 30]]})
    sim, waits, gap = run_feedback(loop, [90.0, 0.0, 270.0])
    assert sim.goal_reached and sim.wall_hits == 0
    assert np.array(waits) == pytest.approx(np.array([[30.0, 0.0], [30.0, 30.0]]), abs=1e-6)
    assert gap >= 2.5 - 1e-9


def test_feedback_follows_diagonal_corridors() -> None:
    """Nothing assumes walls along the axes: a 45° corridor, a right-angle turn, pointing 7° off."""
    ridge = parse_map({"corridor_width": 6.0, "path": [[0, 0], [20, 20], [40, 0]]})
    sim, waits, gap = run_feedback(ridge, [45.0 + 7.0, 135.0 - 7.0])
    assert sim.goal_reached and sim.wall_hits == 0
    assert np.array(waits) == pytest.approx(np.array([[20.0, 20.0]]), abs=1e-6)
    assert gap == pytest.approx(1.5, abs=1e-6)
