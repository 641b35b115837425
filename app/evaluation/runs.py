"""Accuracy runs as the CLI asks for them: one config, or every ray method under both presets."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, get_args

from app.config import PRESETS, PointbotConfig, RayMethod, preset_config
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
) -> list[RenderedTrial]:
    return render_trials(trial_specs(trials, seed, variation), progress=progress)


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
