"""Scripted scenarios make the recognizer produce exactly the gestures they script."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from app.config import preset_config
from app.device.source import iter_frames
from app.device.synthetic import SensorNoise
from app.device.synthetic.scenarios import SCENARIOS, ScenarioSource, make_scenario
from app.pipeline.recognizer import Recognizer

POINTING_SCENARIOS = ["pointing", "passers-by", "noise-skeletons", "walk-in-out"]


def started_events(scenario, preset: str) -> list[dict]:
    recognizer = Recognizer(preset_config(preset))
    events = [e for frame in scenario.frames() for e in recognizer.process(frame)]
    return [e for e in events if e["type"] == "pointing_started"]


def heading_error(a: float, b: float) -> float:
    return abs((a - b + 180.0) % 360.0 - 180.0)


@pytest.mark.parametrize("name", POINTING_SCENARIOS)
@pytest.mark.parametrize("preset", ["paper", "robust"])
def test_scripted_gestures_are_recognised_at_their_headings(name: str, preset: str) -> None:
    scenario = make_scenario(name)
    started = started_events(scenario, preset)
    assert len(started) == len(scenario.truth) > 0
    for event, truth in zip(started, scenario.truth, strict=True):
        assert event["body_id"] == "operator"
        assert event["arm"] == truth.arm
        assert heading_error(event["heading_deg"], truth.heading_deg) < 1.0
        expected = truth.expected_detection_t(hold_s=1.0)
        if preset == "paper":  # the paper's criterion alone: exact to the frame
            assert event["t"] == pytest.approx(expected, abs=1e-9)
        else:  # the One Euro filter may delay the band entry by a frame or two
            assert expected - 1e-9 <= event["t"] <= expected + 2 / 30 + 1e-9
        assert truth.t_band_enter < event["t"] < truth.t_lower


def test_scripted_speeds_are_recognised() -> None:
    scenario = make_scenario("pointing", headings=(0.0, 40.0, -40.0),
                             speed_heights=(-0.6, 0.0, 0.25))  # fmt: skip
    started = started_events(scenario, "paper")
    speeds = [e["speed"] for e in started]
    # Equation 2: D = (4 - 1) / 1.2 * (H + 0.6) + 1.
    assert speeds == pytest.approx([1.0, 2.5, 2.5 + 0.25 * 2.5], abs=1e-6)
    assert [t.speed_hand_height_m for t in scenario.truth] == pytest.approx([-0.6, 0.0, 0.25])


@pytest.mark.parametrize("name", POINTING_SCENARIOS)
@pytest.mark.parametrize("smoothed", [False, True])
def test_with_the_sensor_model_every_gesture_is_still_caught(name: str, smoothed: bool) -> None:
    noise = SensorNoise.kinect_smoothed() if smoothed else SensorNoise()
    scenario = make_scenario(name, noise=noise, seed=11)
    started = started_events(scenario, "robust")
    assert len(started) == len(scenario.truth)
    for event, truth in zip(started, scenario.truth, strict=True):
        assert event["body_id"] == "operator"
        # Joint bias (1 cm) and jitter tilt the shoulder->hand line by a few degrees.
        assert heading_error(event["heading_deg"], truth.heading_deg) < 5.0


def test_everyday_actions_fool_the_paper_but_not_robust() -> None:
    scenario = make_scenario("everyday")
    assert len(scenario.negatives) == 7 and not scenario.truth
    assert len(started_events(scenario, "paper")) == 7  # one per action
    assert started_events(scenario, "robust") == []
    noisy = make_scenario("everyday", noise=SensorNoise(), seed=5)
    assert started_events(noisy, "robust") == []


def test_scenarios_are_reproducible() -> None:
    for name in SCENARIOS:
        a = list(make_scenario(name, noise=SensorNoise(), seed=2).frames())
        b = list(make_scenario(name, noise=SensorNoise(), seed=2).frames())
        assert [f.t for f in a] == [f.t for f in b]
        assert all(
            np.array_equal(p.joints, q.joints, equal_nan=True)
            for x, y in zip(a, b, strict=True)
            for p, q in zip(x.bodies, y.bodies, strict=True)
        )


def test_passers_by_and_ghosts_appear_but_never_steer() -> None:
    frames = list(make_scenario("passers-by").frames())
    ids = {b.id for f in frames for b in f.bodies}
    assert {"operator", "passer-1", "passer-2"} <= ids
    per_frame = [len(f.bodies) for f in frames]
    assert min(per_frame) == 1 and max(per_frame) == 3
    ghosts = make_scenario("noise-skeletons", rate_hz=3.0)
    ghost_ids = {b.id for f in ghosts.frames() for b in f.bodies if b.id.startswith("ghost-")}
    assert len(ghost_ids) > 20
    assert {e["body_id"] for e in started_events(ghosts, "robust")} == {"operator"}


def test_walk_in_and_out_of_view() -> None:
    scenario = make_scenario("walk-in-out")
    frames = list(scenario.frames())
    present = [bool(f.bodies) for f in frames]
    assert not present[0] and not present[-1]
    first, last = present.index(True), len(present) - 1 - present[::-1].index(True)
    assert all(present[first : last + 1])
    assert frames[first].t < scenario.truth[0].t_start


def test_scenario_source_loops_with_increasing_time() -> None:
    source = ScenarioSource("pointing", headings=(0.0,), realtime=False, loop=True)
    times = [source.read().t for _ in range(300)]  # type: ignore[union-attr]
    assert all(b > a for a, b in itertools.pairwise(times))
    assert source.status().detail["passes"] >= 1
    finite = ScenarioSource("pointing", headings=(0.0,), realtime=False)
    assert len(list(iter_frames(finite))) == len(list(finite.scenario.frames()))


@pytest.mark.parametrize("body", ["child", "small", "medium", "tall", "broad"])
def test_every_body_size_points_exactly(body: str) -> None:
    scenario = make_scenario("pointing", body=body, speed_heights=[0.0] * 7)
    started = started_events(scenario, "robust")
    assert len(started) == 7
    for event, truth in zip(started, scenario.truth, strict=True):
        # Robust filters the joints: at detection the arm's line has settled to 0.01°.
        assert heading_error(event["heading_deg"], truth.heading_deg) < 0.01
        assert event["speed"] == pytest.approx(2.5, abs=0.01)  # the hand at head height
