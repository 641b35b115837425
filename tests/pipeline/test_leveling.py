"""Leveling: the sensor's tilt from config or from spines, and what it does to events."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.config import DetectionConfig, PointbotConfig, preset_config
from app.device.synthetic import SensorNoise, SyntheticPerson, VirtualOperator
from app.pipeline.arrival import ArmHistory, rise_extension
from app.pipeline.leveling import (
    TiltEstimator,
    angles_from_up,
    leveling_rotation,
    up_from_angles,
)
from app.pipeline.recognizer import Recognizer


@pytest.mark.parametrize(("pitch", "roll"), [(0.0, 0.0), (15.0, 0.0), (-8.0, 4.0), (17.0, -6.0)])
def test_angles_round_trip_and_the_rotation_straightens_up(pitch: float, roll: float) -> None:
    up = up_from_angles(pitch, roll)
    assert angles_from_up(up) == pytest.approx((pitch, roll), abs=1e-9)
    rotation = leveling_rotation(up)
    assert rotation @ np.array(up) == pytest.approx([0.0, 1.0, 0.0], abs=1e-12)
    assert rotation @ rotation.T == pytest.approx(np.eye(3), abs=1e-12)
    assert np.linalg.det(rotation) == pytest.approx(1.0)


def test_pitched_down_sensor_sees_up_leaning_toward_it() -> None:
    # Nose down: the world's up leans toward the sensor (−Z) in camera space.
    x, y, z = up_from_angles(15.0, 0.0)
    assert z == pytest.approx(-math.sin(math.radians(15.0)))
    assert x == 0.0 and y > 0.0
    # Rolled clockwise seen from behind: up leans toward camera +X.
    assert up_from_angles(0.0, 5.0)[0] > 0.0


def _spine(up: tuple[float, float, float], length: float = 0.5) -> tuple[list[float], list[float]]:
    base = [0.1, -0.2, 2.5]
    return base, [base[i] + length * up[i] for i in range(3)]


def test_estimator_converges_and_ignores_bending_people() -> None:
    estimator = TiltEstimator()
    up = up_from_angles(14.0, -3.0)
    assert estimator.up is None
    for k in range(60):
        estimator.observe(k / 30, [_spine(up)])
    assert estimator.angles() == pytest.approx((14.0, -3.0), abs=1e-6)
    # Someone bending over for 3 s (spine 45° off) and a noise skeleton with a 2 m spine.
    bent = up_from_angles(14.0 + 45.0, -3.0)
    for k in range(60, 150):
        estimator.observe(k / 30, [_spine(bent), _spine(up, length=2.0), _spine(up)])
    assert estimator.angles() == pytest.approx((14.0, -3.0), abs=1e-6)
    assert estimator.rejected == 180


def test_estimator_needs_a_moment_of_evidence() -> None:
    estimator = TiltEstimator()
    for k in range(5):
        estimator.observe(k / 30, [_spine(up_from_angles(10.0, 0.0))])
    assert estimator.up is None  # 0.13 s is not enough
    for k in range(5, 15):
        estimator.observe(k / 30, [_spine(up_from_angles(10.0, 0.0))])
    assert estimator.up is not None


def _tilted_gesture(pitch: float, roll: float, elevation: float) -> list:
    operator = VirtualOperator(
        SyntheticPerson(),
        noise=SensorNoise.none(),
        pitch_deg=pitch,
        roll_deg=roll,
        band=DetectionConfig(),
    )
    frames = operator.idle(1.0, t0=0.0)
    gesture = operator.point(
        45.0, t0=operator.next_t(0.0, 1.0), elevation_deg=elevation, arm="right"
    )
    return frames + gesture.frames


@pytest.mark.parametrize("level", ["auto", "config"])
def test_a_tilted_sensor_is_levelled_from_spines_or_config(level: str) -> None:
    frames = _tilted_gesture(16.0, 3.0, elevation=20.0)
    config = PointbotConfig().patched(
        {"sensor": {"level": level, "pitch_deg": 16.0, "roll_deg": 3.0}}
    )
    recognizer = Recognizer(config)
    events = [e for f in frames for e in recognizer.process(f)]
    first = next(e for e in events if e["type"] == "pointing_started")
    # The synthetic person stands upright (up to a slight sway): auto finds the tilt.
    assert recognizer.sensor_tilt_deg() == pytest.approx((16.0, 3.0), abs=0.3)
    assert first["elevation_deg"] == pytest.approx(20.0, abs=0.2)
    assert first["heading_deg"] == pytest.approx(45.0, abs=0.5)
    # The ray is in sensor space: turned by the tilt, its elevation there is not 20°.
    ray = np.array(first["ray"]["direction"])
    assert np.linalg.norm(ray) == pytest.approx(1.0)
    world = leveling_rotation(up_from_angles(16.0, 3.0)) @ ray
    assert math.degrees(math.asin(world[1])) == pytest.approx(20.0, abs=0.2)
    assert abs(math.degrees(math.asin(ray[1])) - 20.0) > 3.0


def test_without_leveling_a_tilted_sensor_misjudges_elevation() -> None:
    frames = _tilted_gesture(16.0, 0.0, elevation=20.0)
    config = preset_config("robust").patched({"sensor": {"level": "off"}})
    recognizer = Recognizer(config)
    first = next(
        e for f in frames for e in recognizer.process(f) if e["type"] == "pointing_started"
    )
    assert abs(first["elevation_deg"] - 20.0) > 5.0


def _history(samples: list[tuple[float, float, float]]) -> ArmHistory:
    history = ArmHistory()
    for sample in samples:
        history.add(*sample)
    return history


def test_rise_extension_tells_a_swing_from_an_unfolding_arm() -> None:
    # Pointing: a straight arm swings up from hanging (−80°) to +15° in 0.5 s, then holds.
    swing = [(k / 30, -80.0 + 95.0 * min(1.0, k / 15), 0.98) for k in range(45)]
    assert rise_extension(_history(swing), 0.5, 1.5, 15.0, 25.0) == pytest.approx(0.98)
    # A push: the hand comes from the chest (bent, 0.4) at about the same height.
    push = [(k / 30, -30.0 + 30.0 * min(1.0, k / 15), 0.4 + 0.58 * min(1.0, k / 15))
            for k in range(45)]  # fmt: skip
    extension = rise_extension(_history(push), 0.5, 1.5, 0.0, 25.0)
    assert extension is not None and extension < 0.6
    # A throw's follow-through comes from above: no rise at all.
    throw = [(k / 30, 60.0 - 70.0 * min(1.0, k / 8), 0.95) for k in range(45)]
    assert rise_extension(_history(throw), 0.3, 1.5, -10.0, 25.0) is None
    # An arm first seen already in the pose: nothing to judge, the benefit of the doubt.
    held = [(k / 30, 10.0, 0.99) for k in range(45)]
    assert rise_extension(_history(held), 0.0, 1.5, 10.0, 25.0) == 1.0
