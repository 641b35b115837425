"""The soak benchmark's load is what it claims (the run itself is `pointbot bench --only soak`)."""

from __future__ import annotations

from app.bench import BENCHMARKS, ON_REQUEST
from app.bench.soak import BODIES, producer_frames
from app.device.frame_format import frame_from_obj


def test_each_producer_sends_six_valid_bodies_one_of_them_pointing() -> None:
    frames = producer_frames(seed=1)
    assert len(frames) > 300
    for k, obj in enumerate(frames[:: len(frames) // 20]):
        frame = frame_from_obj({**obj, "t": k / 30})
        assert sorted(b.id for b in frame.bodies) == [str(i) for i in range(1, BODIES + 1)]
    hands = [obj["bodies"][0]["joints"]["HandRight"][1] for obj in frames]
    assert max(hands) - min(hands) > 0.5  # body 1 raises its arm and lowers it again


def test_the_soak_runs_only_when_asked_for() -> None:
    assert "soak" in BENCHMARKS and "soak" in ON_REQUEST
