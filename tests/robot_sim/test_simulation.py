"""The Simulation API the server drives: events to commands, hits, the fail-safe, the goal."""

from __future__ import annotations

import json

import numpy as np
import pytest

from app.config import PointbotConfig, RobotConfig
from app.robot_sim.map import load_map
from app.robot_sim.simulation import Simulation


@pytest.fixture
def sim() -> Simulation:
    return Simulation(load_map("hallway"), RobotConfig(), controller="open-loop")


def pointing(kind: str, heading: float, speed: float = 2.0, t: float = 0.0) -> dict:
    return {"type": kind, "t": t, "body_id": "1", "heading_deg": heading, "speed": speed}


def test_starts_at_the_start_facing_the_first_corridor(sim: Simulation) -> None:
    assert (sim.pose.x, sim.pose.y, sim.pose.heading_deg) == (5.0, 5.0, 90.0)
    assert sim.t == 0.0 and not sim.done


def test_fail_safe_no_command_no_motion(sim: Simulation) -> None:
    for _ in range(300):
        assert sim.step(0.1) == []
    assert (sim.pose.x, sim.pose.y) == (5.0, 5.0)
    assert sim.t == pytest.approx(30.0)
    assert sim.distance == 0.0


@pytest.mark.parametrize("loss", ["tracking_lost", "operator_changed"])
def test_losing_the_operator_stops_the_robot(sim: Simulation, loss: str) -> None:
    sim.step(0.5, [pointing("pointing_started", 90.0, 2.0)])
    assert sim.pose.x == pytest.approx(6.0)
    sim.step(0.5, [{"type": loss, "t": 0.5, "body_id": "1"}])
    assert sim.pose.x == pytest.approx(6.0) and sim.pose.speed == 0.0
    sim.step(1.0)
    assert sim.pose.x == pytest.approx(6.0)


def test_open_loop_holds_heading_after_the_gesture_ends(sim: Simulation) -> None:
    sim.step(1.0, [pointing("pointing_started", 90.0, 2.0)])
    sim.step(1.0, [{"type": "pointing_ended", "t": 1.0, "body_id": "1", "reason": "hand_lowered"}])
    assert (sim.pose.x, sim.pose.y) == pytest.approx((9.0, 5.0))
    assert sim.gestures == 1 and sim.commands == 1


def test_updates_steer_only_when_enabled() -> None:
    hallway = load_map("hallway")
    off = Simulation(hallway, RobotConfig(follow_updates=False), controller="open-loop")
    on = Simulation(hallway, RobotConfig(follow_updates=True), controller="open-loop")
    for s in (off, on):
        s.step(0.1, [pointing("pointing_started", 90.0, 2.0)])
        s.step(1.0, [pointing("pointing_updated", 90.0, 4.0)])
    assert off.pose.x == pytest.approx(5.0 + 0.2 + 2.0)
    assert on.pose.x == pytest.approx(5.0 + 0.2 + 4.0)
    assert on.gestures == off.gestures == 1


def test_wall_hit_exact_contact_then_stop(sim: Simulation) -> None:
    """North from the start: the wall is at y = 8, the robot (r = 1.5) stops at y = 6.5."""
    notices = []
    sim.command(0.0, 2.0)
    for _ in range(10):
        notices += sim.step(0.1)
    hits = [n for n in notices if n["type"] == "wall_hit"]
    assert len(hits) == 1
    assert hits[0]["center"] == pytest.approx([5.0, 6.5], abs=1e-9)
    assert hits[0]["point"] == pytest.approx([5.0, 8.0], abs=1e-9)
    # 0.25 s turning north in place, then 1.5 px at 2 px/s: touching at t = 1.0 s.
    assert hits[0]["t"] == pytest.approx(1.0)
    assert sim.pose.y == pytest.approx(6.5, abs=1e-8) and sim.pose.y < 6.5
    assert sim.wall_hits == 1 and sim.state()["command"] is None
    # Pointing into the same wall again presses on it: stopped, not a second hit.
    sim.command(0.0, 2.0)
    sim.step(0.1)
    assert sim.wall_hits == 1 and sim.pose.y < 6.5
    # Backing off and driving in again is a new hit.
    sim.command(180.0, 2.0)
    sim.step(1.0)  # 0.5 s turning around, 1 px south
    assert sim.pose.y == pytest.approx(5.5, abs=1e-8)
    sim.command(0.0, 2.0)
    notices = sim.step(2.0)
    assert sim.wall_hits == 2 and notices[0]["point"] == pytest.approx([5.0, 8.0])


def test_huge_time_step_does_not_tunnel(sim: Simulation) -> None:
    """East at 20 px/s for 100 s: stops at the first corner's far wall (x = 32), not beyond."""
    sim.command(90.0, 20.0)
    notices = sim.step(100.0)
    assert notices[0]["type"] == "wall_hit"
    assert notices[0]["center"] == pytest.approx([30.5, 5.0], abs=1e-9)
    assert notices[0]["point"] == pytest.approx([32.0, 5.0], abs=1e-9)
    assert sim.distance == pytest.approx(25.5, abs=1e-8)


def test_goal_reached_ends_the_run() -> None:
    hallway = load_map("hallway")
    sim = Simulation(hallway, RobotConfig(), controller="open-loop")
    # Drive the centre line with exact headings: turn in place (90° at 360°/s takes 0.25 s),
    # then one step of exactly the corridor's length at 2 px/s; every vertex is hit exactly.
    headings = [90, 0, 270, 0, 90, 0, 270, 0, 90, 0, 270]
    notices: list[dict] = []
    for leg, heading in enumerate(headings):
        start, end = hallway.path[leg], hallway.path[leg + 1]
        sim.command(float(heading), 2.0)
        if leg > 0:
            sim.step(0.25)
            assert sim.pose.position == pytest.approx(start, abs=1e-9)  # turned in place
            assert sim.pose.heading_deg == heading
        notices = sim.step(float(np.linalg.norm(end - start)) / 2.0)
        assert sim.pose.position == pytest.approx(end, abs=1e-9)
    assert sim.done and sim.goal_reached and sim.wall_hits == 0
    assert [n.to_json() for n in notices] == [
        {"type": "goal_reached", "t": pytest.approx(187.0 / 2.0 + 10 * 0.25)}
    ]
    assert sim.distance == pytest.approx(187.0)
    t = sim.t
    assert sim.step(1.0) == [] and sim.t == t  # finished: the clock stops
    metrics = sim.metrics()
    assert metrics["success"] is True and metrics["completion_time_s"] == pytest.approx(96.0)
    assert metrics["avg_speed"] == pytest.approx(187.0 / 96.0)


def test_malformed_events_are_counted_not_fatal(sim: Simulation) -> None:
    sim.apply_events(
        [
            {"type": "pointing_started", "heading_deg": "north", "speed": 1.0},
            {"type": "pointing_started", "speed": 1.0},
            {"type": "mystery"},
            "not a dict",  # type: ignore[list-item]
        ]
    )
    assert sim.ignored_events == 4 and sim.gestures == 0
    with pytest.raises(ValueError, match="finite"):
        sim.command(float("nan"), 1.0)
    with pytest.raises(ValueError, match="dt"):
        sim.step(-1.0)


def test_state_is_json_and_reset_restores_the_start(sim: Simulation) -> None:
    sim.command(90.0, 2.0)
    for _ in range(20):
        sim.step(0.1)
    state = json.loads(json.dumps(sim.state().to_json()))
    assert state["robot"]["x"] == pytest.approx(9.0) and state["robot"]["radius"] == 1.5
    assert state["controller"] == "open-loop" and state["goal_reached"] is False
    assert state["metrics"]["path_length"] == pytest.approx(4.0)
    assert state["trail"][0] == [5.0, 5.0] and state["trail"][-1][0] == pytest.approx(9.0)
    assert len(state["trail"]) == 11  # 0.2 px steps: a point every other step (>= 0.25 px)
    assert "trail" not in sim.state(trail=False).to_json()
    sim.reset()
    assert (sim.pose.x, sim.pose.y, sim.t, sim.distance) == (5.0, 5.0, 0.0, 0.0)
    assert sim.state()["command"] is None


def test_set_config_switches_controller_and_accepts_a_full_config(sim: Simulation) -> None:
    sim.set_config(PointbotConfig().robot.model_copy(update={"controller": "feedback"}))
    assert sim.state()["controller"] == "feedback"
    full = Simulation(load_map("hallway"), PointbotConfig())
    assert full.config.controller == "feedback"


@pytest.mark.parametrize("controller", ["open-loop", "feedback"])
def test_zero_step_applies_events_without_moving(controller: str) -> None:
    sim = Simulation(load_map("hallway"), RobotConfig(), controller=controller)
    assert sim.step(0.0, [pointing("pointing_started", 90.0, 3.0)]) == []
    assert (sim.pose.x, sim.t, sim.gestures) == (5.0, 0.0, 1)
    sim.step(1.0)
    assert sim.pose.x == pytest.approx(8.0)


def test_trail_is_capped_for_long_sessions(sim: Simulation) -> None:
    from app.robot_sim.simulation import TRAIL_MAX_POINTS

    # Back and forth along the first corridor, 0.5 px a step: a trail point every driving step.
    for k in range(8000):
        if k % 30 == 0:
            sim.command(90.0 if (k // 30) % 2 == 0 else 270.0, 10.0)
        sim.step(0.05)
    assert sim.wall_hits == 0 and sim.distance > TRAIL_MAX_POINTS * 0.5  # > 4000 points made
    trail = sim.state()["trail"]
    assert len(trail) == TRAIL_MAX_POINTS
    assert trail[-1] == [sim.pose.x, sim.pose.y]


def test_awaiting_command_is_what_the_operator_sees() -> None:
    hallway = load_map("hallway")
    sim = Simulation(hallway, RobotConfig(), controller="feedback")
    assert sim.awaiting_command and sim.state()["awaiting_command"] is True
    sim.command(90.0, 3.0)
    sim.step(0.1)
    assert not sim.awaiting_command and not sim.waiting
    notices = []
    while not sim.waiting and sim.t < 20.0:
        notices += sim.step(0.1)
    assert sim.awaiting_command and notices[-1]["type"] == "waiting"
    assert sim.pose.position == pytest.approx(hallway.path[1], abs=1e-6)
    sim.command(0.0, 3.0)
    sim.step(0.1)
    assert not sim.awaiting_command
