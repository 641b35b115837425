"""Accuracy runs as the CLI asks for them: one config, or every ray method under both presets."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, get_args

from app.config import PRESETS, PointbotConfig, preset_config
from app.detection_config import RayMethod
from app.evaluation.protocol import (
    Progress,
    RenderedTrial,
    TrialResult,
    render_trials,
    score_trials,
    trial_specs,
)
from app.evaluation.summary import summarize
from app.evaluation.variation import PoseVariation

RAY_METHODS: tuple[str, ...] = get_args(RayMethod)


def accuracy_config(preset: str = "robust", method: str | None = None) -> PointbotConfig:
    """A preset, with the ray method replaced when one is given."""
    config = preset_config(preset)  # type: ignore[arg-type]
    if method is not None:
        config = config.patched({"detection": {"ray_method": method}})
    return config


def prepare(
    trials: int,
    seed: int,
    variation: PoseVariation | None = None,
    progress: Progress | None = None,
    pitch_deg: float = 0.0,
    roll_deg: float = 0.0,
) -> list[RenderedTrial]:
    return render_trials(
        trial_specs(trials, seed, variation),
        progress=progress,
        pitch_deg=pitch_deg,
        roll_deg=roll_deg,
    )


#: Other conditions ``eval accuracy`` runs the protocol under, besides the level sensor:
#: (name, pose variation, sensor pitch, sensor roll, config patch).
TILT_PITCH_DEG, TILT_ROLL_DEG = 15.0, 3.0
SCENARIOS: tuple[tuple[str, PoseVariation, float, float, dict[str, Any]], ...] = (
    ("tilted sensor (pitch 15°, roll 3°)", PoseVariation(), TILT_PITCH_DEG, TILT_ROLL_DEG, {}),
    (
        "floor targets (30–40° down, floor_pointing on)",
        PoseVariation.floor(),
        0.0,
        0.0,
        {"detection": {"floor_pointing": True}},
    ),
    (
        "floor targets, tilted sensor",
        PoseVariation.floor(),
        TILT_PITCH_DEG,
        TILT_ROLL_DEG,
        {"detection": {"floor_pointing": True}},
    ),
)


def run_scenarios(
    trials: int, seed: int, config: PointbotConfig, progress: Progress | None = None
) -> list[dict[str, Any]]:
    """The protocol under each of :data:`SCENARIOS`, with ``config`` plus the scenario's patch."""
    out = []
    for name, variation, pitch, roll, patch in SCENARIOS:
        rendered = prepare(trials, seed, variation, pitch_deg=pitch, roll_deg=roll)
        scenario_config = config.patched(patch) if patch else config
        summary, _ = run_accuracy(rendered, scenario_config, progress)
        out.append(
            {
                "name": name,
                "preset": config.preset,
                "sensor_pitch_deg": pitch,
                "sensor_roll_deg": roll,
                "elevation_deg": [variation.elevation_min_deg, variation.elevation_max_deg],
                "overall": summary["overall"],
                "targets": summary["targets"],
            }
        )
    return out


def run_accuracy(
    rendered: Sequence[RenderedTrial], config: PointbotConfig, progress: Progress | None = None
) -> tuple[dict[str, Any], list[TrialResult]]:
    """The JSON summary of one config over the rendered trials, and the raw results."""
    results = score_trials(rendered, config, progress)
    summary = summarize(results, config.detection.hold_s)
    summary["config"] = {"preset": config.preset, "method": config.detection.ray_method}
    return summary, results


def compare_configs() -> list[PointbotConfig]:
    """Both presets × every ray method, the default (robust, shoulder-hand) first."""
    presets = ["robust", *[p for p in PRESETS if p != "robust"]]
    return [accuracy_config(p, m) for p in presets for m in RAY_METHODS]


def run_compare(
    rendered: Sequence[RenderedTrial], progress: Progress | None = None
) -> dict[str, Any]:
    """``{"runs": [summary, ...]}``, one per config of :func:`compare_configs`."""
    return {"runs": [run_accuracy(rendered, c, progress)[0] for c in compare_configs()]}
