"""The paper's accuracy protocol (Tables 1 and 2) on synthetic people.

A person stands 1 m in front of the sensor facing it and points in each of the seven directions
N, NW, W, SW, SE, E, NE (S would be behind the body), ``trials`` times each. Every trial is a
different person drawn from :mod:`app.evaluation.variation` with the sensor model's Kinect v2
noise, rendered once and then replayed through as many recognizer configs as asked, so a
comparison of methods or presets is on exactly the same frames.

What is measured per trial, from the first ``pointing_started`` of the gesture:

- **error**: the unsigned angle between the *intended* heading and the event's heading: what
  the paper's Table 1 reports (the person's own aim error is part of it, as it was in the
  paper);
- **recognizer error**: the same against the heading the arm really pointed at, i.e. what the
  recognizer itself adds;
- **detection time**: the event's time minus the moment the hand really entered the shoulder
  band (continuous ground truth), i.e. the hold time plus everything the sensor's frame rate and
  the recognizer add;
- **latency**: the event's time minus the time of the first delivered frame at which an ideal
  recognizer could have fired: one that sees the true joints, starts its hold at the first
  delivered frame inside the band and fires at the first delivered frame ``hold_s`` later (on
  the sensor's own, jittered timestamps). This is what the recognizer itself adds to the hold;
  the issue's target is at most one frame.

A trial without a ``pointing_started`` is a miss; misses are counted, not averaged in.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from app.config import PointbotConfig
from app.device.synthetic import SensorNoise, Sway, SyntheticPerson, VirtualOperator
from app.device.synthetic.operator import GestureTruth
from app.evaluation.variation import PoseVariation, TrialSpec, sample_trial
from app.pipeline.geometry import heading_difference_deg
from app.pipeline.recognizer import Recognizer
from app.pipeline.skeleton import Frame

#: The paper's seven directions (Table 1's order) and their map headings.
DIRECTIONS: dict[str, float] = {
    "N": 0.0,
    "NW": 315.0,
    "W": 270.0,
    "SW": 225.0,
    "SE": 135.0,
    "E": 90.0,
    "NE": 45.0,
}
FPS = 30.0

Progress = Callable[[int], None]


@dataclass(frozen=True, slots=True)
class RenderedTrial:
    """A trial's frames and ground truth, reusable across configs."""

    spec: TrialSpec
    frames: list[Frame]
    truth: GestureTruth


@dataclass(frozen=True, slots=True)
class TrialResult:
    direction: str
    index: int
    detected: bool
    error_deg: float = math.nan
    recognizer_error_deg: float = math.nan
    detection_s: float = math.nan
    recognizer_detection_s: float = math.nan
    latency_s: float = math.nan
    arm: str = ""
    arm_correct: bool = False


def trial_specs(
    trials: int,
    seed: int = 0,
    variation: PoseVariation | None = None,
    directions: Sequence[str] = tuple(DIRECTIONS),
) -> list[TrialSpec]:
    """``trials`` specs per direction, direction-major; one seed gives one trial set."""
    rng = np.random.default_rng(seed)
    variation = variation or PoseVariation()
    return [
        sample_trial(rng, name, DIRECTIONS[name], i, variation)
        for name in directions
        for i in range(trials)
    ]


def render_trial(spec: TrialSpec, noise: SensorNoise | None = None) -> RenderedTrial:
    """Idle for ``spec.idle_s`` (the filter settles, the body is seen), then one gesture."""
    person = SyntheticPerson(
        body_id="1", shape=spec.shape, placement=spec.placement, sway=Sway(seed=spec.seed)
    )
    operator = VirtualOperator(
        person, fps=FPS, noise=SensorNoise() if noise is None else noise, seed=spec.seed
    )
    frames = operator.idle(spec.idle_s, t0=0.0)
    gesture = operator.point(
        spec.heading_deg,
        t0=operator.next_t(0.0, spec.idle_s),
        arm=spec.arm,
        speed_hand_height_m=spec.speed_hand_height_m,
        aim_error_deg=spec.aim_error_deg,
        elevation_deg=spec.elevation_deg,
        raise_s=spec.raise_s,
        hold_s=spec.hold_s,
    )
    return RenderedTrial(spec, frames + gesture.frames, gesture.truth)


def ideal_detection_t(trial: RenderedTrial, hold_s: float) -> float:
    """When an ideal recognizer fires on this trial's delivered frames (see the module doc).

    Frames are delivered on the grid ``k / FPS`` with timestamp jitter and the odd dropped frame;
    the ground truth says which grid times have the hand inside the band.
    """
    truth = trial.truth
    first_inside: float | None = None
    for frame in trial.frames:
        grid_t = round(frame.t * FPS) / FPS
        if first_inside is None:
            if grid_t >= truth.t_band_enter_frame - 1e-6 and grid_t < truth.t_lower:
                first_inside = frame.t
            continue
        if frame.t - first_inside >= hold_s - 1e-6:
            return frame.t
    return math.nan


def score_trial(trial: RenderedTrial, config: PointbotConfig) -> TrialResult:
    """Replays one trial through a fresh recognizer; scores its first pointing_started."""
    recognizer = Recognizer(config)
    spec, truth = trial.spec, trial.truth
    for frame in trial.frames:
        for event in recognizer.process(frame):
            if event.type != "pointing_started" or event.t < truth.t_start:
                continue
            ideal_t = ideal_detection_t(trial, config.detection.hold_s)
            return TrialResult(
                direction=spec.direction,
                index=spec.index,
                detected=True,
                error_deg=heading_difference_deg(event.heading_deg, truth.intended_heading_deg),
                recognizer_error_deg=heading_difference_deg(event.heading_deg, truth.heading_deg),
                detection_s=event.t - truth.t_band_enter,
                recognizer_detection_s=float(event.detection_s),
                latency_s=event.t - ideal_t,
                arm=event.arm,
                arm_correct=event.arm == truth.arm,
            )
    return TrialResult(direction=spec.direction, index=spec.index, detected=False)


def render_trials(
    specs: Sequence[TrialSpec], noise: SensorNoise | None = None, progress: Progress | None = None
) -> list[RenderedTrial]:
    rendered = []
    for spec in specs:
        rendered.append(render_trial(spec, noise))
        if progress is not None:
            progress(1)
    return rendered


def score_trials(
    trials: Sequence[RenderedTrial], config: PointbotConfig, progress: Progress | None = None
) -> list[TrialResult]:
    results = []
    for trial in trials:
        results.append(score_trial(trial, config))
        if progress is not None:
            progress(1)
    return results
