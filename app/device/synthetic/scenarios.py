"""Scripted synthetic scenes, with their ground truth.

Each builder returns a :class:`Scenario`: actors with scripts, optional flickering noise
skeletons and sensor model, and the truth of every pointing gesture the operator makes. The same
scenario renders to the same frames every time (``frames()`` restarts the seeded randomness).

Scenes (:data:`SCENARIOS`, by name for ``--source scenario --scenario NAME``):

- ``pointing``: one operator pointing at a sequence of headings, arms and speeds;
- ``passers-by``: the operator plus people walking across the room, in and out of view;
- ``noise-skeletons``: the operator plus short-lived random skeletons, as a Kinect sometimes
  reports;
- ``walk-in-out``: a person walks into view, stops, points twice and walks out;
- ``everyday``: everyday actions that bring hands to shoulder height without pointing (no truth:
  a robust recognizer must stay silent).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from app.device.source import Clock, EndOfStream, PulledSource, Sleep
from app.device.synthetic.body_model import BODY_PRESETS, Placement, Side
from app.device.synthetic.motions import (
    ACTION_KINDS,
    EverydayAction,
    PointingMotion,
    Sway,
    Walk,
)
from app.device.synthetic.operator import GestureTruth, gesture_truth, natural_arm
from app.device.synthetic.person import Actor, Segment, SyntheticPerson, frame_times, in_view
from app.device.synthetic.sensor_model import SensorModel, SensorNoise
from app.pipeline.skeleton import INFERRED, NUM_JOINTS, Body, Frame


@dataclass(frozen=True, slots=True)
class FlickerNoise:
    """Random "ghost" skeletons that appear for a few frames: joints scattered in a small blob.

    Their bone lengths are implausible, which is how a recognizer can tell them from people.
    """

    rate_hz: float = 0.5
    min_frames: int = 1
    max_frames: int = 8
    seed: int = 0


class _FlickerGenerator:
    def __init__(self, spec: FlickerNoise, fps: float) -> None:
        self.spec = spec
        self.fps = fps
        self.rng = np.random.default_rng(spec.seed)
        self.live: list[tuple[str, int, np.ndarray]] = []
        self.ids = itertools.count(1)

    def bodies(self) -> list[Body]:
        rng = self.rng
        if rng.random() < self.spec.rate_hz / self.fps:
            centre = np.array([rng.uniform(-1.0, 1.0), rng.uniform(-0.5, 0.8), rng.uniform(1.5, 4)])
            lifetime = int(rng.integers(self.spec.min_frames, self.spec.max_frames + 1))
            self.live.append((f"ghost-{next(self.ids)}", lifetime, centre))
        out = []
        survivors = []
        for body_id, remaining, centre in self.live:
            joints = centre + rng.normal(0.0, 0.12, (NUM_JOINTS, 3))
            tracking = np.where(rng.random(NUM_JOINTS) < 0.6, INFERRED, 2)
            out.append(Body.from_arrays(body_id, joints, tracking))
            if remaining > 1:
                survivors.append((body_id, remaining - 1, centre))
        self.live = survivors
        return out


@dataclass(frozen=True, slots=True)
class Scenario:
    """A scripted scene: who does what when, how the sensor sees it, and the truth."""

    name: str
    actors: tuple[Actor, ...]
    duration_s: float
    fps: float = 30.0
    noise: SensorNoise | None = None
    seed: int = 0
    flicker: FlickerNoise | None = None
    #: Every pointing gesture of the operator, in time order.
    truth: tuple[GestureTruth, ...] = ()
    #: ``(t_from, t_to, action)`` windows of movements that are not pointing.
    negatives: tuple[tuple[float, float, str], ...] = ()
    operator_id: str = "operator"
    notes: dict[str, Any] = field(default_factory=dict)

    def with_noise(self, noise: SensorNoise | None, seed: int | None = None) -> Scenario:
        return replace(self, noise=noise, seed=self.seed if seed is None else seed)

    def frames(self) -> Iterator[Frame]:
        """Renders the scene, reproducibly: the same frames on every call."""
        sensor = SensorModel(self.noise, self.seed) if self.noise is not None else None
        flicker = _FlickerGenerator(self.flicker, self.fps) if self.flicker else None
        for t in frame_times(0.0, self.duration_s, self.fps):
            bodies = [b for b in (a.body_at(float(t)) for a in self.actors) if b is not None]
            if flicker is not None:
                bodies.extend(flicker.bodies())
            frame = Frame(float(t), tuple(bodies))
            if sensor is None:
                yield frame
            elif (noisy := sensor.apply(frame)) is not None:
                yield noisy


def _operator(body: str, seed: int, placement: Placement | None = None) -> SyntheticPerson:
    if body not in BODY_PRESETS:
        raise ValueError(f"unknown body {body!r}; expected one of {', '.join(BODY_PRESETS)}")
    shape = BODY_PRESETS[body]
    return SyntheticPerson("operator", shape, placement or Placement(), Sway(seed=seed))


def _pointing_segments(
    person: SyntheticPerson,
    headings: Sequence[float],
    arms: Sequence[Side | None] | None,
    speed_heights: Sequence[float | None] | None,
    t_first: float,
    gap_s: float,
    hold_s: float,
    fps: float,
    placement: Placement | None = None,
) -> tuple[list[Segment], list[GestureTruth], float]:
    segments, truth = [], []
    t = t_first
    standing = person if placement is None else person.at(placement)
    for i, heading in enumerate(headings):
        arm = (arms[i] if arms else None) or natural_arm(heading, standing.placement.facing_deg)
        speed = speed_heights[i] if speed_heights else None
        motion = PointingMotion(heading, arm, speed, hold_s=hold_s)
        t = round(t * fps) / fps  # gestures start on the frame grid, so truth matches frames
        segments.append(Segment(t, motion, placement))
        truth.append(gesture_truth(motion, standing, t, fps))
        t += motion.duration_s + gap_s
    return segments, truth, t


def pointing(
    headings: Sequence[float] = (0.0, 45.0, -45.0, 90.0, -90.0, 135.0, -135.0),
    arms: Sequence[Side | None] | None = None,
    speed_heights: Sequence[float | None] | None = None,
    gap_s: float = 1.5,
    hold_s: float = 1.8,
    body: str = "medium",
    noise: SensorNoise | None = None,
    seed: int = 0,
    fps: float = 30.0,
) -> Scenario:
    """The operator points at each heading in turn (natural arm unless given)."""
    person = _operator(body, seed)
    segments, truth, end = _pointing_segments(
        person, headings, arms, speed_heights, 1.0, gap_s, hold_s, fps
    )
    return Scenario(
        "pointing", (Actor(person, segments),), end, fps, noise, seed, truth=tuple(truth)
    )


def passers_by(
    headings: Sequence[float] = (0.0, 60.0, -60.0, 30.0),
    walkers: int = 2,
    noise: SensorNoise | None = None,
    seed: int = 0,
    fps: float = 30.0,
) -> Scenario:
    """The operator points while people walk across behind them, in and out of view."""
    base = pointing(headings, noise=noise, seed=seed, fps=fps)
    rng = np.random.default_rng(seed + 1000)
    actors = list(base.actors)
    for n in range(walkers):
        z = float(rng.uniform(2.8, 3.8))
        shape = BODY_PRESETS[str(rng.choice(["small", "medium", "tall", "broad"]))]
        person = SyntheticPerson(f"passer-{n + 1}", shape, Placement(z_m=z), Sway(seed=seed + n))
        start, end = ((-3.5, z), (3.5, z)) if n % 2 == 0 else ((3.5, z), (-3.5, z))
        walk = Walk(start, end, float(rng.uniform(0.9, 1.4)))
        t = float(rng.uniform(0.0, 2.0))
        segments = []
        while t < base.duration_s:
            segments.append(Segment(t, walk))
            t += walk.duration_s + float(rng.uniform(0.5, 3.0))
            walk = Walk(walk.end, walk.start, walk.speed_m_s)
        actors.append(Actor(person, segments, present=None, field_of_view=True))
    return replace(base, name="passers-by", actors=tuple(actors))


def noise_skeletons(
    headings: Sequence[float] = (0.0, 45.0, -45.0),
    rate_hz: float = 1.0,
    noise: SensorNoise | None = None,
    seed: int = 0,
    fps: float = 30.0,
) -> Scenario:
    """The operator points while random ghost skeletons flicker in and out."""
    base = pointing(headings, noise=noise, seed=seed, fps=fps)
    return replace(base, name="noise-skeletons", flicker=FlickerNoise(rate_hz, seed=seed))


def walk_in_out(
    headings: Sequence[float] = (30.0, -30.0),
    noise: SensorNoise | None = None,
    seed: int = 0,
    fps: float = 30.0,
) -> Scenario:
    """Someone walks into view, faces the sensor, points at each heading, walks out."""
    person = _operator("medium", seed, Placement(x_m=-3.5, z_m=2.2))
    walk_in = Walk((-3.5, 2.2), (0.0, 2.2), 1.2)
    standing = Placement(x_m=0.0, z_m=2.2, facing_deg=0.0)
    segments = [Segment(0.0, walk_in)]
    pointing_segments, truth, t = _pointing_segments(
        person, headings, None, None, walk_in.duration_s + 0.8, 1.0, 1.8, fps, standing
    )
    segments += pointing_segments
    walk_out = Walk((0.0, 2.2), (3.5, 2.2), 1.2)
    segments.append(Segment(t, walk_out))
    duration = t + walk_out.duration_s + 1.0
    actor = Actor(person, segments, field_of_view=True)
    return Scenario("walk-in-out", (actor,), duration, fps, noise, seed, truth=tuple(truth))


def everyday(
    kinds: Sequence[str] = ACTION_KINDS,
    action_s: float = 6.0,
    gap_s: float = 1.0,
    body: str = "medium",
    noise: SensorNoise | None = None,
    seed: int = 0,
    fps: float = 30.0,
) -> Scenario:
    """Everyday actions one after another: hands at shoulder height, but no pointing."""
    person = _operator(body, seed)
    segments, negatives = [], []
    t = 1.0
    for kind in kinds:
        if kind not in ACTION_KINDS:
            raise ValueError(f"unknown action {kind!r}; expected one of {', '.join(ACTION_KINDS)}")
        segments.append(Segment(t, EverydayAction(kind, action_s)))  # type: ignore[arg-type]
        negatives.append((t, t + action_s, kind))
        t += action_s + gap_s
    return Scenario(
        "everyday", (Actor(person, segments),), t, fps, noise, seed, negatives=tuple(negatives)
    )


#: Scenario builders by name.
SCENARIOS: dict[str, Callable[..., Scenario]] = {
    "pointing": pointing,
    "passers-by": passers_by,
    "noise-skeletons": noise_skeletons,
    "walk-in-out": walk_in_out,
    "everyday": everyday,
}


def make_scenario(name: str, **options: Any) -> Scenario:
    if name not in SCENARIOS:
        raise ValueError(f"unknown scenario {name!r}; expected one of {', '.join(SCENARIOS)}")
    return SCENARIOS[name](**options)


class ScenarioSource(PulledSource):
    """A scenario as a frame source: paced at 30 Hz or as fast as possible, optionally looping.

    ``noise=True`` applies the default Kinect v2 sensor model.
    """

    def __init__(
        self,
        scenario: str | Scenario = "pointing",
        noise: bool = False,
        seed: int = 0,
        realtime: bool = True,
        loop: bool = False,
        clock: Clock | None = None,
        sleep: Sleep | None = None,
        **options: Any,
    ) -> None:
        if isinstance(scenario, str):
            scenario = make_scenario(
                scenario, noise=SensorNoise() if noise else None, seed=seed, **options
            )
        super().__init__(f"scenario:{scenario.name}", realtime, 1.0, clock, sleep)
        self.scenario = scenario
        self.loop = loop
        self._iter: Iterator[Frame] | None = None
        self._offset = 0.0
        self._passes = 0

    def _open(self) -> None:
        self._iter = self.scenario.frames()

    def _next(self) -> Frame:
        assert self._iter is not None
        try:
            frame = next(self._iter)
        except StopIteration:
            if not self.loop:
                raise EndOfStream(self.name) from None
            self._passes += 1
            self._offset += self.scenario.duration_s
            self._iter = self.scenario.frames()
            frame = next(self._iter)
        return frame if not self._offset else Frame(frame.t + self._offset, frame.bodies)

    def _detail(self) -> dict[str, Any]:
        return {"scenario": self.scenario.name, "passes": self._passes, "loop": self.loop}


def write_scenario(scenario: Scenario, path: str | Path) -> int:
    """Records a scenario to a JSONL file; returns the number of frames written."""
    from app.device.recorder import FrameRecorder

    with FrameRecorder(path, fsync_interval_s=None) as recorder:
        for frame in scenario.frames():
            recorder.write(frame)
        return recorder.frames


__all__ = [
    "SCENARIOS",
    "FlickerNoise",
    "Scenario",
    "ScenarioSource",
    "in_view",
    "make_scenario",
    "write_scenario",
]
