"""The recognizer against the synthetic humans with the Kinect v2 sensor model.

Every everyday action in the synthetic repertoire, for every body size, must give no pointing
event under ``robust`` (the paper's criterion fires on each), while real pointing gestures made by
the same bodies with the same noise are all caught, at the right heading and on time.
"""

from __future__ import annotations

import pytest

from app.config import preset_config
from app.device.synthetic import (
    ACTION_KINDS,
    BODY_PRESETS,
    EverydayAction,
    Placement,
    SensorNoise,
    SyntheticPerson,
)
from app.device.synthetic.operator import VirtualOperator
from app.pipeline.recognizer import Recognizer

SEEDS = (0, 1)


def pointing_events(frames, preset: str) -> list[dict]:
    rec = Recognizer(preset_config(preset))
    return [e for f in frames for e in rec.process(f) if e["type"] == "pointing_started"]


@pytest.mark.parametrize("kind", ACTION_KINDS)
def test_everyday_actions_never_point_under_robust(kind: str) -> None:
    paper_fired = 0
    for seed in SEEDS:
        for shape in BODY_PRESETS.values():
            operator = VirtualOperator(SyntheticPerson(shape=shape), noise=SensorNoise(), seed=seed)
            frames = operator.render(EverydayAction(kind, duration_s=12.0), 0.0)
            assert pointing_events(frames, "robust") == []
            paper_fired += len(pointing_events(frames, "paper"))
    assert paper_fired >= len(SEEDS) * len(BODY_PRESETS)


def angular_error(a: float, b: float) -> float:
    return abs((a - b + 180.0) % 360.0 - 180.0)


@pytest.mark.parametrize("heading", [0.0, 315.0, 270.0, 225.0, 135.0, 90.0, 45.0])
def test_every_body_size_points_at_the_papers_directions(heading: float) -> None:
    errors = []
    for seed in SEEDS:
        for name, shape in BODY_PRESETS.items():
            person = SyntheticPerson(shape=shape, placement=Placement(z_m=1.0))
            operator = VirtualOperator(person, noise=SensorNoise(), seed=seed)
            gesture = operator.point(heading, t0=0.0, speed_hand_height_m=0.0)
            started = pointing_events(gesture.frames, "robust")
            assert len(started) == 1, (name, seed)
            event = started[0]
            errors.append(angular_error(event["heading_deg"], heading))
            # A child's 0.45 m arm turns the sensor's 1 cm joint bias into up to ~5°.
            assert errors[-1] < 6.0, (name, seed, event["heading_deg"])
            assert event["arm"] == gesture.truth.arm
            # Noise can move the band entry by a frame either way, timestamps jitter by up to
            # 10 ms, and inferred frames delay the start.
            delay = event["t"] - gesture.truth.t_band_enter_frame
            assert 1.0 - 1 / 30 - 0.01 <= delay <= 1.0 + 5 / 30, (name, seed, delay)
    assert sum(errors) / len(errors) < 3.0


def test_clean_gestures_are_detected_within_one_frame_of_the_hold() -> None:
    for heading in (0.0, 45.0, 90.0, 270.0, 315.0):
        operator = VirtualOperator(SyntheticPerson(placement=Placement(z_m=1.0)))
        gesture = operator.point(heading, t0=0.0, speed_hand_height_m=0.0)
        for preset, slack in (("paper", 1e-6), ("robust", 1 / 30 + 1e-6)):
            (event,) = pointing_events(gesture.frames, preset)
            assert angular_error(event["heading_deg"], heading) < 0.5
            delay = event["t"] - gesture.truth.expected_detection_t(hold_s=1.0)
            assert 0.0 <= delay + 1e-9 <= slack, (preset, heading, delay)


@pytest.mark.parametrize("heading", [0.0, 90.0, 315.0])
def test_lowering_the_arms_emits_no_updates(heading: float) -> None:
    # Both arms come down together at the end; nothing in between is a command.
    operator = VirtualOperator(SyntheticPerson(), noise=SensorNoise(), seed=1)
    gesture = operator.point(heading, t0=0.0, speed_hand_height_m=0.3)
    rec = Recognizer(preset_config("robust"))
    events = [e for f in gesture.frames for e in rec.process(f) if e["type"] != "operator_changed"]
    assert [e["type"] for e in events] == ["pointing_started", "pointing_ended"]
    started, ended = events
    assert ended["reason"] == "hand_lowered"
    assert angular_error(ended["heading_deg"], started["heading_deg"]) < 1.0
    assert ended["speed"] == pytest.approx(started["speed"], abs=0.05)
