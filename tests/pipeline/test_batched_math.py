"""The batched per-body math gives the events the body-by-body math gave, bit for bit.

The recognizer steps the One Euro filters of all bodies in a frame together and checks hand
contacts for all candidate hands at once. Here every scripted scenario (with sensor noise,
several people, noise skeletons, people walking in and out) and the benchmark's six-person
stream are replayed twice: through the recognizer as it is, and through the same recognizer
with the original body-by-body filter and contact code put back. Events, filtered joints and
verdicts must be identical.
"""

from __future__ import annotations

from unittest import mock

import numpy as np
import pytest

from app.bench.recognizer import synthetic_stream
from app.config import PointbotConfig
from app.device.synthetic import SensorNoise
from app.device.synthetic.scenarios import SCENARIOS, make_scenario
from app.pipeline import recognizer as recognizer_module
from app.pipeline import track as track_module
from app.pipeline.one_euro import OneEuroFilter, filter_together
from app.pipeline.plausibility import count_tracked, implausibilities, implausibility
from app.pipeline.recognizer import Recognizer
from app.pipeline.skeleton import Frame


def _one_by_one(filters, t, xs):
    """The filter as it was: each body's filter called on its own."""
    return np.array([f(t, x) for f, x in zip(filters, xs, strict=True)])


def _hands_touching_as_before(joints, owners, hands, distance_m):
    """The contact check as it was (nan_to_num, then the distances)."""
    stacked = np.nan_to_num(np.stack(joints), nan=1e6)
    points = stacked[owners, hands]
    offsets = stacked[None] - points[:, None, None]
    nearest = (offsets * offsets).sum(axis=-1).min(axis=-1)
    nearest[np.arange(len(owners)), owners] = np.inf
    return (nearest < distance_m**2).any(axis=-1).tolist()


def _each_alone(joints, states, rows, config):
    """Plausibility as it was: each body judged on its own."""
    return [
        implausibility(body_rows, count_tracked(body_states), config)
        for body_rows, body_states in zip(rows, states, strict=True)
    ]


def _replay(frames: list[Frame], config: PointbotConfig):
    recognizer = Recognizer(config)
    events, trace = [], []
    for frame in frames:
        events += recognizer.process(frame)
        state = recognizer.state()
        trace.append([(b.id, b.joints.tobytes(), b.rejected, b.phase) for b in state.bodies])
    return events, trace


def _both(frames: list[Frame], config: PointbotConfig):
    batched = _replay(frames, config)
    with (
        mock.patch.object(recognizer_module, "filter_together", _one_by_one),
        mock.patch.object(track_module, "hands_touching", _hands_touching_as_before),
        mock.patch.object(recognizer_module, "implausibilities", _each_alone),
    ):
        original = _replay(frames, config)
    return batched, original


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_scenarios_give_identical_events(name: str) -> None:
    scenario = make_scenario(name, noise=SensorNoise(), seed=3)
    frames = list(scenario.frames())
    (events, trace), (events_before, trace_before) = _both(frames, PointbotConfig())
    assert events == events_before
    assert trace == trace_before
    if scenario.truth:  # the scenarios with gestures: some are recognised
        assert any(e.to_json()["type"] == "pointing_started" for e in events)


def test_six_people_give_identical_events_and_contacts_are_exercised() -> None:
    frames = synthetic_stream(6, 40.0)
    # Wider contact distance, so that the contact check really fires in this crowd.
    config = PointbotConfig.model_validate({"detection": {"contact_distance_m": 0.7}})
    calls: list[list[bool]] = []
    real = track_module.hands_touching

    def spy(*args):
        calls.append(real(*args))
        return calls[-1]

    with mock.patch.object(track_module, "hands_touching", spy):
        batched = _replay(frames, config)
    assert any(any(c) for c in calls) and any(not all(c) for c in calls)
    (events, trace), original = batched, _both(frames, config)[1]
    assert events == original[0] and trace == original[1]
    assert sum(e.to_json()["type"] == "pointing_started" for e in events) >= 3


def test_batched_filter_matches_each_filter_with_gaps_and_missing_joints() -> None:
    rng = np.random.default_rng(0)
    alone = [OneEuroFilter() for _ in range(6)]
    together = [OneEuroFilter() for _ in range(6)]
    together[5].beta = 3.0  # tuned differently: steps on its own
    alone[5].beta = 3.0
    for k in range(300):
        t = k / 30.0 + (0.004 if k % 7 == 0 else 0.0)
        xs = [rng.normal(size=(25, 3)) for _ in range(6)]
        for x in xs:
            if rng.random() < 0.2:
                x[rng.integers(25)] = np.nan
        present = [i for i in range(6) if rng.random() < 0.85]
        expected = [alone[i](t, xs[i]) for i in present]
        got = filter_together([together[i] for i in present], t, [xs[i] for i in present])
        assert got.shape == (len(present), 25, 3)
        for a, b in zip(expected, got, strict=True):
            assert np.array_equal(a, b, equal_nan=True)
    # Results are the caller's to keep: changing one does not change the filter's state.
    out = filter_together(together[:2], 11.0, [np.zeros((25, 3))] * 2)
    out[0][:] = 99.0
    kept = together[0].value()
    assert kept is not None and not np.any(kept == 99.0)


def test_a_filter_retuned_or_stepped_alone_leaves_its_stack() -> None:
    """The stacked state is reused frame after frame; retuning one member, or stepping it on its
    own, must not leave the others (or it) with stale state."""
    rng = np.random.default_rng(2)
    alone = [OneEuroFilter() for _ in range(3)]
    together = [OneEuroFilter() for _ in range(3)]
    for k in range(90):
        t = k / 30.0
        xs = [rng.normal(size=(25, 3)) for _ in range(3)]
        if k == 30:
            alone[1].beta = together[1].beta = 2.0
        if k == 60:
            alone[2].min_cutoff_hz = together[2].min_cutoff_hz = 0.5
        if k == 45:  # one member filtered on its own for a frame, the others not at all
            expected_alone = alone[0](t, xs[0])
            assert np.array_equal(together[0](t, xs[0]), expected_alone)
            continue
        expected = [f(t, x) for f, x in zip(alone, xs, strict=True)]
        got = filter_together(together, t, xs)
        for a, b in zip(expected, got, strict=True):
            assert np.array_equal(a, b)
    assert together[1].params == (1.5, 2.0, 1.0)


def test_batched_plausibility_gives_the_same_verdicts_and_reasons() -> None:
    """Bodies scaled so that bones land on, just inside and just outside every limit."""
    config = PointbotConfig().body
    frames = synthetic_stream(1, 4.0)
    rng = np.random.default_rng(1)
    joints, tracking = [], []
    for frame in frames[:: max(1, len(frames) // 40)]:
        body = frame.bodies[0]
        for scale in (0.3, 0.6, 0.9999999999, 1.0, 1.5, 2.2, rng.uniform(0.2, 2.5)):
            j = body.joints * scale
            if rng.random() < 0.3:
                j[rng.integers(25)] = np.nan
            states = body.tracking.copy()
            states[rng.integers(25, size=rng.integers(0, 16))] = 1
            joints.append(j)
            tracking.append(states)
    # A torso exactly at its limit, computed as math.dist computes it.
    edge = joints[0].copy()
    edge[3] = edge[0] + np.array([0.0, config.max_torso_m, 0.0])
    joints.append(edge)
    tracking.append(tracking[0])
    stacked, states = np.array(joints), np.array(tracking).tolist()
    rows = stacked.tolist()
    got = implausibilities(stacked, states, rows, config)
    assert got == _each_alone(stacked, states, rows, config)
    assert any(v is None for v in got) and len({v for v in got if v is not None}) > 3
