"""The sensor model: its measured jitter and tracking statistics match its configuration."""

from __future__ import annotations

import numpy as np
import pytest

from app.device.jitter import (
    JOINT_GROUPS,
    WHITE_D2_LAG1,
    ma1_d2_lag1,
    ma1_from_d2_lag1,
    measure_jitter,
)
from app.device.synthetic import SensorModel, SensorNoise, SyntheticPerson
from app.device.synthetic.person import frame_times
from app.device.synthetic.sensor_model import MEASURED_JITTER_M, MEASURED_JITTER_SMOOTHING
from app.pipeline.skeleton import INFERRED, Frame


def static_frames(seconds: float = 60.0) -> list[Frame]:
    """A person standing perfectly still (no sway), so all variation is the sensor's."""
    person = SyntheticPerson(sway=None)
    body = person.body(None, 0.0, 0.0)
    return [Frame(float(t), (body,)) for t in frame_times(0.0, seconds, 30.0)]


def test_measured_jitter_matches_the_configuration() -> None:
    noise = SensorNoise(
        jitter_m={"torso": 0.001, "head": 0.002, "elbows": 0.003, "hands": 0.005,
                  "fingers": 0.008, "legs": 0.0015},
        jitter_smoothing=MEASURED_JITTER_SMOOTHING,
        inferred_fraction={g: 0.0 for g in JOINT_GROUPS},
        drop_prob=0.0,
    )  # fmt: skip
    frames = list(SensorModel(noise, seed=1).apply_all(static_frames()))
    report = measure_jitter(frames)
    for group, sigma in noise.jitter_m.items():
        assert report.sigma_m[group] == pytest.approx(sigma, rel=0.06), group
        # ... and as smoothed as configured: the second difference's lag-1 autocorrelation.
        a = noise.jitter_smoothing[group]
        assert report.d2_lag1[group] == pytest.approx(ma1_d2_lag1(a), abs=0.03), group


def test_white_noise_shows_the_white_autocorrelation() -> None:
    noise = SensorNoise(
        jitter_smoothing={g: 0.0 for g in JOINT_GROUPS},
        inferred_fraction={g: 0.0 for g in JOINT_GROUPS},
        drop_prob=0.0,
    )
    report = measure_jitter(list(SensorModel(noise, seed=6).apply_all(static_frames())))
    for group, sigma in noise.jitter_m.items():
        assert report.sigma_m[group] == pytest.approx(sigma, rel=0.06), group
        assert report.d2_lag1[group] == pytest.approx(WHITE_D2_LAG1, abs=0.03), group
    assert ma1_from_d2_lag1(ma1_d2_lag1(0.37)) == pytest.approx(0.37)


@pytest.mark.parametrize("noise", [SensorNoise(), SensorNoise.kinect_smoothed()])
def test_default_noise_reproduces_the_ntu_measurement(noise: SensorNoise) -> None:
    frames = list(SensorModel(noise, seed=2).apply_all(static_frames()))
    report = measure_jitter(frames)
    for group, sigma in MEASURED_JITTER_M.items():
        assert report.sigma_m[group] == pytest.approx(sigma, rel=0.08), group


def test_inferred_joints_have_the_configured_fraction_and_run_length() -> None:
    fractions = {g: 0.0 for g in JOINT_GROUPS} | {"hands": 0.2, "elbows": 0.1}
    noise = SensorNoise(inferred_fraction=fractions, inferred_run_frames=6.0, drop_prob=0.0)
    frames = list(SensorModel(noise, seed=3).apply_all(static_frames(120.0)))
    report = measure_jitter(frames)
    assert report.inferred_fraction["hands"] == pytest.approx(0.2, abs=0.02)
    assert report.inferred_fraction["elbows"] == pytest.approx(0.1, abs=0.02)
    assert report.inferred_fraction["torso"] == 0.0
    assert report.inferred_run_frames == pytest.approx(6.0, rel=0.12)
    states = np.stack([f.bodies[0].tracking for f in frames])
    assert set(np.unique(states)) <= {INFERRED, 2}


def test_drops_untracked_and_timestamp_jitter() -> None:
    noise = SensorNoise(drop_prob=0.05, untracked_prob=0.02, timestamp_jitter_s=0.002)
    clean = static_frames(100.0)
    frames = list(SensorModel(noise, seed=4).apply_all(clean))
    assert 1 - len(frames) / len(clean) == pytest.approx(0.05, abs=0.01)
    missing = np.mean([np.isnan(f.bodies[0].joints[:, 0]).mean() for f in frames])
    assert missing == pytest.approx(0.02, abs=0.003)
    # Missing joints are marked not tracked.
    for f in frames[:100]:
        body = f.bodies[0]
        assert (body.tracking[np.isnan(body.joints[:, 0])] == 0).all()
    times = np.array([f.t for f in frames])
    assert (np.diff(times) > 0).all()
    offsets = times - np.round(times * 30) / 30
    assert np.std(offsets) == pytest.approx(0.002, rel=0.1)


def test_bias_is_constant_per_body() -> None:
    noise = SensorNoise.none()
    noise = SensorNoise(
        jitter_m=noise.jitter_m, bias_m=0.02, inferred_fraction=noise.inferred_fraction,
        drop_prob=0.0, timestamp_jitter_s=0.0,
    )  # fmt: skip
    clean = static_frames(2.0)
    frames = list(SensorModel(noise, seed=5).apply_all(clean))
    offsets = np.stack(
        [f.bodies[0].joints - c.bodies[0].joints for f, c in zip(frames, clean, strict=True)]
    )
    assert np.allclose(offsets, offsets[0])
    assert np.std(offsets[0]) == pytest.approx(0.02, rel=0.35)


def test_no_noise_passes_frames_unchanged_and_reset_reproduces() -> None:
    clean = static_frames(1.0)
    out = list(SensorModel(SensorNoise.none(), seed=0).apply_all(clean))
    pairs = zip(out, clean, strict=True)
    assert all(np.array_equal(a.bodies[0].joints, b.bodies[0].joints) for a, b in pairs)
    model = SensorModel(SensorNoise(), seed=9)
    first = list(model.apply_all(clean))
    model.reset()
    second = list(model.apply_all(clean))
    assert all(np.array_equal(a.bodies[0].joints, b.bodies[0].joints, equal_nan=True)
               for a, b in zip(first, second, strict=True))  # fmt: skip
