"""The accuracy protocol: trial sets, exact scoring on an ideal person, the summary's figures."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.config import preset_config
from app.device.synthetic import SensorNoise
from app.evaluation.protocol import (
    DIRECTIONS,
    FPS,
    TrialResult,
    render_trial,
    score_trial,
    trial_specs,
)
from app.evaluation.summary import PAPER_OVERALL_MEAN_DEG, summarize
from app.evaluation.variation import PoseVariation


def test_trial_set_is_seeded_direction_major_and_varied() -> None:
    a, b = trial_specs(4, seed=3), trial_specs(4, seed=3)
    assert a == b
    assert trial_specs(4, seed=4) != a
    assert [s.direction for s in a] == [d for d in DIRECTIONS for _ in range(4)]
    assert [s.heading_deg for s in a[::4]] == list(DIRECTIONS.values())
    heights = {s.shape.height_m for s in a}
    assert len(heights) == len(a)
    assert all(1.50 <= h <= 1.95 for h in heights)
    assert all(abs(s.elevation_deg) <= 9.0 for s in a)
    assert all(abs(s.placement.z_m - 1.0) < 0.2 for s in a)
    # Lateral targets turn the body part of the way: W faces left of north, E right of it.
    west = [s.placement.facing_deg for s in a if s.direction == "W"]
    east = [s.placement.facing_deg for s in a if s.direction == "E"]
    assert np.mean(west) < -5.0 < 5.0 < np.mean(east)
    # Arms: the target's side, except straight ahead where handedness decides.
    assert {s.arm for s in a if s.direction in ("W", "NW", "SW")} == {"left"}
    assert {s.arm for s in a if s.direction in ("E", "NE", "SE")} == {"right"}


def test_aim_error_is_scattered_around_zero_with_the_documented_sd() -> None:
    errors = [s.aim_error_deg for s in trial_specs(300, seed=0)]
    assert abs(np.mean(errors)) < 0.3
    assert np.std(errors) == pytest.approx(PoseVariation().aim_sd_deg, rel=0.1)


@pytest.mark.parametrize("direction", list(DIRECTIONS))
def test_ideal_person_on_a_perfect_sensor_is_measured_exactly(direction: str) -> None:
    """No aim error, no noise: the paper preset is exact and fires on the ideal frame."""
    spec = next(
        s
        for s in trial_specs(1, seed=0, variation=PoseVariation.none())
        if s.direction == direction
    )
    trial = render_trial(spec, noise=SensorNoise.none())
    paper = score_trial(trial, preset_config("paper"))
    assert paper.detected and paper.arm_correct
    assert paper.error_deg == pytest.approx(0.0, abs=1e-6)
    assert paper.latency_s == pytest.approx(0.0, abs=1e-9)
    assert paper.recognizer_detection_s == pytest.approx(1.0, abs=1e-6)
    # Detection time from the continuous band entry: the hold plus under one frame of sampling.
    assert 1.0 <= paper.detection_s < 1.0 + 1.0 / FPS
    robust = score_trial(trial, preset_config("robust"))
    assert robust.detected
    assert robust.error_deg < 0.01  # the One Euro filter still converging
    # The filter delays the band entry by at most one frame.
    assert -1e-9 <= robust.latency_s <= 1.0 / FPS + 1e-9


def test_ideal_detection_follows_the_delivered_timestamps() -> None:
    """With sensor noise the paper preset (no filter) fires on the ideal frame unless joint
    bias and jitter move the hand across the band's edge a frame or two early or late."""
    specs = trial_specs(3, seed=2)
    latencies = [
        score_trial(render_trial(s), preset_config("paper")).latency_s * FPS for s in specs
    ]
    assert all(abs(v) < 3.5 for v in latencies)
    assert abs(np.mean(latencies)) < 0.5
    assert sum(abs(v) < 1e-6 for v in latencies) >= len(latencies) * 0.6


def test_aim_error_shows_in_error_but_not_in_recognizer_error() -> None:
    variation = PoseVariation.none()
    spec = trial_specs(1, seed=0, variation=variation)[2]  # W
    from dataclasses import replace

    spec = replace(spec, aim_error_deg=3.0)
    result = score_trial(render_trial(spec, SensorNoise.none()), preset_config("paper"))
    assert result.error_deg == pytest.approx(3.0, abs=1e-6)
    assert result.recognizer_error_deg == pytest.approx(0.0, abs=1e-6)


def _result(direction: str, error: float | None, detection: float = 1.05) -> TrialResult:
    if error is None:
        return TrialResult(direction, 0, detected=False)
    return TrialResult(
        direction,
        0,
        detected=True,
        error_deg=error,
        recognizer_error_deg=error / 2,
        detection_s=detection,
        recognizer_detection_s=1.0,
        latency_s=0.0,
        arm="right",
        arm_correct=True,
    )


def test_summary_has_the_issue_json_shape_and_exact_figures() -> None:
    results = [_result("N", e) for e in (1.0, 2.0, 6.0)] + [_result("N", None)]
    results += [_result("E", 4.0, detection=1.02)]
    summary = summarize(results, hold_s=1.0)
    n = summary["directions"]["N"]
    assert set(n) >= {
        "mean_error_deg",
        "median_error_deg",
        "std_error_deg",
        "mean_detection_s",
        "trials",
    }
    assert n["mean_error_deg"] == 3.0
    assert n["median_error_deg"] == 2.0
    assert n["std_error_deg"] == pytest.approx(math.sqrt(7.0), abs=1e-4)  # sample sd
    assert (n["trials"], n["detected"]) == (4, 3)
    assert list(summary["directions"]) == ["N", "E"]
    overall = summary["overall"]
    assert set(overall) >= {"mean_error_deg", "std_error_deg", "mean_detection_s"}
    assert overall["mean_error_deg"] == pytest.approx(13.0 / 4, abs=1e-4)
    assert overall["mean_detection_s"] == pytest.approx((3 * 1.05 + 1.02) / 4, abs=1e-4)
    targets = summary["targets"]
    assert targets["paper_mean_error_deg"] == PAPER_OVERALL_MEAN_DEG
    assert targets["mean_error_below_paper"] is True
    assert targets["latency_limit_s"] == pytest.approx(1 / 30, abs=1e-4)
    assert targets["latency_within_limit"] is True  # every latency was 0 here


def test_summary_of_only_misses_is_null_not_nan() -> None:
    summary = summarize([_result("W", None)], hold_s=1.0)
    assert summary["directions"]["W"]["mean_error_deg"] is None
    assert summary["targets"]["mean_error_below_paper"] is False
