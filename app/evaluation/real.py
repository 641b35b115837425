"""``pointbot eval real``: recall on real pointing, false events on real and synthetic negatives.

Real people are the measure: synthetic people point the way the model says they do, real ones
do not (they raise the hand 0.10–0.19 m above the shoulder, the sensor is tilted, they pause with
an extended arm between actions). This runs the recognizer on

- **real pointing recordings** (by default the NTU RGB+D A031 clips the repository carries in
  ``tests/data/ntu-pointing``): per clip, detected or not, arm, heading, elevation and detection
  frame under each preset, against the reference arm and heading of ``labels.json`` beside them;
- **real negatives** (by default ``tests/data/ntu``): pointing events per minute, every one a
  false alarm;
- a **trade-off sweep** of the main thresholds (elevation band, hold time, the rise cue): recall
  on the real clips and on synthetic real-like pointing (level and floor targets), false events
  per minute on the real negatives and on the synthetic everyday actions (every kind, every body
  size), so the operating point is chosen on recall *and* false events.

The real data are few (three pointing clips of two people, four negative clips of three people):
the real figures say "works on these people", not "works on people"; the synthetic columns
widen the base, with the caveat that they are synthetic.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from app.config import PointbotConfig, preset_config
from app.device.recordings import read_recording
from app.device.synthetic import (
    ACTION_KINDS,
    BODY_PRESETS,
    EverydayAction,
    SensorNoise,
    SyntheticPerson,
    VirtualOperator,
)
from app.evaluation.negatives import recording_seconds
from app.evaluation.protocol import RenderedTrial, render_trials, trial_specs
from app.evaluation.variation import PoseVariation
from app.pipeline.events import PointingStarted
from app.pipeline.geometry import heading_difference_deg
from app.pipeline.recognizer import Recognizer
from app.pipeline.skeleton import Frame

DATA_DIR = Path(__file__).resolve().parents[2] / "tests" / "data"
POSITIVES_DIR = DATA_DIR / "ntu-pointing"
NEGATIVES_DIR = DATA_DIR / "ntu"
LABELS_FILE = "labels.json"
#: A detection's heading counts as right within this of the reference (deg).
HEADING_TOLERANCE_DEG = 15.0
FPS = 30.0

Progress = Callable[[int], None]


def default_positives() -> list[Path]:
    return sorted(POSITIVES_DIR.glob("*.skeleton"))


def default_negatives() -> list[Path]:
    return sorted(NEGATIVES_DIR.glob("*.skeleton"))


def _labels(paths: Sequence[Path]) -> dict[str, dict[str, Any]]:
    """Reference labels from every ``labels.json`` in the recordings' folders, by file stem."""
    labels: dict[str, dict[str, Any]] = {}
    for folder in sorted({p.parent for p in paths}):
        file = folder / LABELS_FILE
        if file.is_file():
            labels.update(json.loads(file.read_text(encoding="utf-8")).get("clips", {}))
    return labels


def _started(frames: Sequence[Frame], config: PointbotConfig) -> list[PointingStarted]:
    recognizer = Recognizer(config)
    return [e for f in frames for e in recognizer.process(f) if isinstance(e, PointingStarted)]


@dataclass(frozen=True, slots=True)
class Corpus:
    """Everything the sweep replays, read or rendered once."""

    positives: dict[str, list[Frame]]
    labels: dict[str, dict[str, Any]]
    negatives: dict[str, list[Frame]]
    synthetic_pointing: list[RenderedTrial]
    synthetic_floor: list[RenderedTrial]
    synthetic_negatives: list[list[Frame]]

    @property
    def negative_seconds(self) -> float:
        return sum(recording_seconds(f) for f in self.negatives.values())

    @property
    def synthetic_negative_seconds(self) -> float:
        return sum(recording_seconds(f) for f in self.synthetic_negatives)


def load_corpus(
    positives: Sequence[Path],
    negatives: Sequence[Path],
    synthetic_trials: int = 2,
    seed: int = 0,
    on_warning: Callable[[str], None] | None = None,
) -> Corpus:
    """Reads the recordings and renders the synthetic sets (every action × body size, 12 s)."""
    synthetic_negatives = []
    for i, kind in enumerate(ACTION_KINDS):
        for j, shape in enumerate(BODY_PRESETS.values()):
            operator = VirtualOperator(
                SyntheticPerson(shape=shape), noise=SensorNoise(), seed=seed + 31 * i + j
            )
            synthetic_negatives.append(operator.render(EverydayAction(kind, duration_s=12.0), 0.0))
    return Corpus(
        positives={p.stem: list(read_recording(p, on_warning=on_warning)) for p in positives},
        labels=_labels(positives),
        negatives={p.stem: list(read_recording(p, on_warning=on_warning)) for p in negatives},
        synthetic_pointing=render_trials(trial_specs(synthetic_trials, seed)),
        synthetic_floor=render_trials(trial_specs(synthetic_trials, seed, PoseVariation.floor())),
        synthetic_negatives=synthetic_negatives,
    )


def clip_result(
    name: str, frames: Sequence[Frame], config: PointbotConfig, label: dict[str, Any] | None
) -> dict[str, Any]:
    """One real pointing clip under one config: the first pointing_started and its checks."""
    events = _started(frames, config)
    if not events:
        return {"detected": False, "events": 0}
    first = events[0]
    t0 = frames[0].t
    result: dict[str, Any] = {
        "detected": True,
        "events": len(events),
        "arm": first["arm"],
        "heading_deg": round(first["heading_deg"], 2),
        "elevation_deg": round(first["elevation_deg"], 2),
        "frame": round((first["t"] - t0) * FPS),
        "t_s": round(first["t"] - t0, 3),
        "detection_s": round(first["detection_s"], 3),
    }
    if label is not None:
        error = heading_difference_deg(first["heading_deg"], float(label["heading_deg"]))
        low_high = label.get("heading_range_deg")
        if low_high is not None:
            low, high = (float(v) for v in low_high)
            inside = (
                heading_difference_deg(first["heading_deg"], (low + high) / 2) <= (high - low) / 2
            )
            error = (
                0.0
                if inside
                else min(
                    heading_difference_deg(first["heading_deg"], low),
                    heading_difference_deg(first["heading_deg"], high),
                )
            )
        result["heading_error_deg"] = round(error, 2)
        result["arm_correct"] = first["arm"] == label["arm"]
        result["correct"] = result["arm_correct"] and error <= HEADING_TOLERANCE_DEG
    return result


def _synthetic_recall(trials: Sequence[RenderedTrial], config: PointbotConfig) -> float | None:
    if not trials:
        return None
    hits = 0
    for trial in trials:
        events = [e for e in _started(trial.frames, config) if e.t >= trial.truth.t_start]
        hits += bool(events) and (
            heading_difference_deg(events[0]["heading_deg"], trial.truth.heading_deg)
            <= HEADING_TOLERANCE_DEG
        )
    return round(hits / len(trials), 3)


def _per_minute(events: int, seconds: float) -> float | None:
    return round(events / seconds * 60.0, 3) if seconds > 0 else None


def operating_point(corpus: Corpus, config: PointbotConfig) -> dict[str, Any]:
    """Recall and false events of one config over the whole corpus."""
    clips = {
        name: clip_result(name, frames, config, corpus.labels.get(name))
        for name, frames in corpus.positives.items()
    }
    correct = sum(bool(c.get("correct", c["detected"])) for c in clips.values())
    negative_events = sum(len(_started(f, config)) for f in corpus.negatives.values())
    synthetic_events = sum(len(_started(f, config)) for f in corpus.synthetic_negatives)
    return {
        "real_recall": round(correct / len(clips), 3) if clips else None,
        "real_detected": correct,
        "real_clips": len(clips),
        "real_negative_events": negative_events,
        "real_negative_per_minute": _per_minute(negative_events, corpus.negative_seconds),
        "synthetic_recall": _synthetic_recall(corpus.synthetic_pointing, config),
        "synthetic_floor_recall": _synthetic_recall(corpus.synthetic_floor, config),
        "synthetic_negative_events": synthetic_events,
        "synthetic_negative_per_minute": _per_minute(
            synthetic_events, corpus.synthetic_negative_seconds
        ),
    }


#: The sweep: (label, preset, detection patch). The first row is the default operating point.
SWEEP: tuple[tuple[str, str, dict[str, Any]], ...] = (
    ("robust (default): −15..+50°, hold 1 s, rise cue", "robust", {}),
    ("band −5..+50°", "robust", {"min_elevation_deg": -5.0}),
    ("band −25..+50°", "robust", {"min_elevation_deg": -25.0}),
    ("band −15..+30°", "robust", {"max_elevation_deg": 30.0}),
    ("band −15..+70°", "robust", {"max_elevation_deg": 70.0}),
    ("floor pointing on: −50..+50°", "robust", {"floor_pointing": True}),
    ("hold 0.5 s", "robust", {"hold_s": 0.5}),
    ("hold 0.8 s", "robust", {"hold_s": 0.8}),
    ("hold 1.5 s", "robust", {"hold_s": 1.5}),
    ("rise cue off", "robust", {"require_rise": False}),
    ("rise cue off, floor pointing on", "robust", {"require_rise": False, "floor_pointing": True}),
    ("robust checks, paper's height band", "robust", {"criterion": "height"}),
    ("paper (±0.13 m, 1 s)", "paper", {}),
    ("paper, tolerance 0.2 m", "paper", {"tolerance_m": 0.2}),
)


def sweep(corpus: Corpus, progress: Progress | None = None) -> list[dict[str, Any]]:
    rows = []
    for label, preset, patch in SWEEP:
        config = preset_config(preset)  # type: ignore[arg-type]
        if patch:
            config = config.patched({"detection": patch})
        rows.append(
            {"label": label, "preset": preset, "patch": patch, **operating_point(corpus, config)}
        )
        if progress is not None:
            progress(1)
    return rows


def evaluate_real(
    positives: Sequence[Path] | None = None,
    negatives: Sequence[Path] | None = None,
    with_sweep: bool = True,
    on_warning: Callable[[str], None] | None = None,
    progress: Progress | None = None,
) -> dict[str, Any]:
    """The whole report as one JSON-ready dict (see the module doc)."""
    positives = default_positives() if positives is None else list(positives)
    negatives = default_negatives() if negatives is None else list(negatives)
    corpus = load_corpus(positives, negatives, on_warning=on_warning)
    presets = {name: preset_config(name) for name in ("robust", "paper")}
    clips: dict[str, Any] = {}
    for name, frames in corpus.positives.items():
        entry: dict[str, Any] = {"frames": len(frames), "label": corpus.labels.get(name)}
        for preset, config in presets.items():
            entry[preset] = clip_result(name, frames, config, corpus.labels.get(name))
        robust, paper = entry["robust"], entry["paper"]
        if robust["detected"] and paper["detected"]:
            entry["robust_minus_paper_frames"] = robust["frame"] - paper["frame"]
        clips[name] = entry
    negative_files: dict[str, Any] = {}
    for name, frames in corpus.negatives.items():
        seconds = recording_seconds(frames)
        negative_files[name] = {"seconds": round(seconds, 3)}
        for preset, config in presets.items():
            events = len(_started(frames, config))
            negative_files[name][preset] = {
                "events": events,
                "per_minute": _per_minute(events, seconds),
            }
    return {
        "positives": clips,
        "negatives": negative_files,
        "negative_seconds": round(corpus.negative_seconds, 3),
        "synthetic_negative_seconds": round(corpus.synthetic_negative_seconds, 3),
        "tradeoff": sweep(corpus, progress) if with_sweep else [],
    }
