"""The experiment end to end: synthetic frames -> real recognizer -> controller -> robot."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from app.cli import app
from app.config import PointbotConfig
from app.device.synthetic import VirtualOperator
from app.pipeline.recognizer import Recognizer
from app.robot_sim.experiment import RESULT_KEYS, run_experiment, run_trial, summarize
from app.robot_sim.map import load_map
from app.robot_sim.operator import HallwayOperator, IdleRenderer, draw_aim_error
from app.robot_sim.simulation import Simulation


@pytest.fixture(scope="module")
def hallway():
    return load_map("hallway")


def test_aim_errors_follow_the_papers_spread() -> None:
    rng = np.random.default_rng(7)
    errors = np.array([draw_aim_error(rng, 3.59, 2.18) for _ in range(20000)])
    # |N(3.59, 2.18)| folded at zero: mean 3.66, and both signs equally often.
    assert np.abs(errors).mean() == pytest.approx(3.66, abs=0.05)
    assert np.abs(errors).std() == pytest.approx(2.05, abs=0.05)
    assert (errors > 0).mean() == pytest.approx(0.5, abs=0.02)
    assert draw_aim_error(rng, 2.0, 0.0) in (2.0, -2.0)


def test_idle_shortcut_renders_the_synthetic_body_exactly() -> None:
    body = VirtualOperator()
    idle = IdleRenderer(body)
    for t in (0.0, 0.5, 7.25, 61.0):
        fast = idle.frame(t).bodies[0]
        slow = body.idle(1.0 / 30.0, t)[0].bodies[0]
        assert fast.id == slow.id
        np.testing.assert_allclose(fast.joints, slow.joints, atol=1e-12)


def test_operator_gestures_go_through_the_recognizer(hallway) -> None:
    """The first gesture: pointed east with the paper's error, recognised, the robot leaves."""
    config = PointbotConfig()
    sim = Simulation(hallway, config.robot, controller="open-loop")
    recognizer = Recognizer(config)
    operator = HallwayOperator(sim, config, np.random.default_rng([0, 0]))
    started = []
    for k in range(150):
        events = recognizer.process(operator.frame(k / 30.0))
        started += [e for e in events if e["type"] == "pointing_started"]
        sim.step(1.0 / 30.0, events)
    assert len(operator.gestures) == 1 and len(started) == 1
    intended = operator.gestures[0]
    assert intended["why"] == "start" and intended["heading_deg"] == pytest.approx(90.0)
    aimed = intended["heading_deg"] + intended["error_deg"]
    assert started[0]["heading_deg"] == pytest.approx(aimed, abs=0.5)
    # Recognised about 1.6 s after the gesture began (raise to the band, then the 1 s hold).
    assert started[0]["t"] - intended["t"] == pytest.approx(operator.latency_s, abs=0.05)
    assert sim.gestures == 1 and sim.pose.x > 5.5


def test_feedback_trials_need_one_gesture_per_corner_and_hit_nothing(hallway) -> None:
    result = run_experiment(hallway, PointbotConfig(), trials=2, seed=3, controller="feedback")
    for trial in result["trials"]:
        assert trial["success"] is True and trial["wall_hits"] == 0
        assert trial["gestures"] == 11  # the start and one per corner
        assert 60.0 < trial["completion_time_s"] < 75.0
        assert trial["path_length"] == pytest.approx(187.0 - hallway.goal_radius, abs=0.2)
    assert result["mean"]["success"] == 1.0 and result["mean"]["trials"] == 2


def test_open_loop_trial_lands_in_the_papers_regime(hallway) -> None:
    trial = run_trial(hallway, PointbotConfig(), seed=0, trial=1, controller="open-loop")
    assert trial.success and trial.wall_hits >= 1
    assert trial.gestures >= 11 + 1  # at least one extra gesture after a hit
    assert 55.0 < trial.completion_time_s < 130.0
    assert trial.avg_speed == pytest.approx(trial.path_length / trial.completion_time_s)


def test_trials_are_deterministic_per_seed_and_independent_of_count(hallway) -> None:
    config = PointbotConfig()
    a = run_trial(hallway, config, seed=5, trial=1, controller="open-loop")
    b = run_trial(hallway, config, seed=5, trial=1, controller="open-loop")
    assert a == b
    both = run_experiment(hallway, config, trials=2, seed=5, controller="open-loop")
    assert both["trials"][1] == a.to_json()
    other = run_trial(hallway, config, seed=6, trial=1, controller="open-loop")
    assert other != a


def test_summary_means_and_failed_trials(hallway) -> None:
    config = PointbotConfig().patched({"robot": {"trial_time_limit_s": 5.0}})
    result = run_experiment(hallway, config, trials=1, seed=0, controller="feedback")
    trial = result["trials"][0]
    assert trial["success"] is False and trial["completion_time_s"] is None
    assert trial["elapsed_s"] == pytest.approx(5.0) and trial["frames"] == 150
    assert result["mean"]["completion_time_s"] is None and result["mean"]["success"] == 0.0
    assert summarize([])["gestures"] is None
    with pytest.raises(ValueError, match="trials"):
        run_experiment(hallway, config, trials=0)


def test_cli_json_output() -> None:
    runner = CliRunner()
    out = runner.invoke(
        app,
        [
            "sim",
            "--trials",
            "1",
            "--seed",
            "2",
            "--controller",
            "feedback",
            "--json",
            "--set",
            "robot.trial_time_limit_s=90",
        ],
    )
    assert out.exit_code == 0, out.output
    data = json.loads(out.stdout)
    assert set(data) == {"trials", "mean"}
    assert set(RESULT_KEYS) <= set(data["trials"][0]) and set(RESULT_KEYS) <= set(data["mean"])
    assert data["trials"][0]["controller"] == "feedback" and data["trials"][0]["seed"] == 2
    assert data["mean"]["wall_hits"] == 0.0


def test_cli_table_and_bad_map(tmp_path) -> None:
    runner = CliRunner()
    out = runner.invoke(app, ["sim", "--trials", "1", "--set", "robot.trial_time_limit_s=3"])
    assert out.exit_code == 0, out.output
    assert "mean" in out.stdout and "feedback" in out.stdout
    bad = tmp_path / "bad.json"
    bad.write_text('{"path": []}', encoding="utf-8")
    out = runner.invoke(app, ["sim", "--trials", "1", "--map", str(bad)])
    assert out.exit_code != 0
    assert "corridor_width" in out.output
