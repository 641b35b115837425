"""Trial results reduced to the figures the paper reports (and the JSON ``eval`` prints)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from app.evaluation.protocol import DIRECTIONS, TrialResult

#: The paper's Table 1 (mean error per direction, degrees) and its overall figures.
PAPER_MEAN_ERROR_DEG: dict[str, float] = {
    "N": 4.10,
    "NW": 4.69,
    "W": 2.82,
    "SW": 5.28,
    "SE": 2.31,
    "E": 2.21,
    "NE": 3.77,
}
PAPER_MEDIAN_ERROR_DEG: dict[str, float] = {"NW": 4.67, "SW": 5.61}
PAPER_OVERALL_MEAN_DEG = 3.59
PAPER_OVERALL_SD_DEG = 2.18
#: Table 2: the mean time to detect and compute a gesture, over all 70 trials.
PAPER_MEAN_DETECTION_S = 0.39
#: pointbot's own goal for the overall mean error (deg), both against the intended target and
#: against the arm's true direction.
GOAL_MEAN_ERROR_DEG = 2.0


def _stat(values: Sequence[float], fn: Any) -> float | None:
    """``None`` (JSON null) rather than NaN when nothing was detected."""
    finite = [v for v in values if not math.isnan(v)]
    return round(float(fn(finite)), 4) if finite else None


def _sd(values: Sequence[float]) -> float:
    # Sample sd (n − 1), as a paper reporting 10 trials would compute it; 0 for one value.
    return float(np.std(values, ddof=1)) if len(values) > 1 else 0.0


def group_figures(results: Sequence[TrialResult]) -> dict[str, Any]:
    detected = [r for r in results if r.detected]
    errors = [r.error_deg for r in detected]
    return {
        "mean_error_deg": _stat(errors, np.mean),
        "median_error_deg": _stat(errors, np.median),
        "std_error_deg": _stat(errors, _sd),
        "max_error_deg": _stat(errors, np.max),
        "mean_recognizer_error_deg": _stat([r.recognizer_error_deg for r in detected], np.mean),
        "mean_detection_s": _stat([r.detection_s for r in detected], np.mean),
        "max_detection_s": _stat([r.detection_s for r in detected], np.max),
        "mean_latency_s": _stat([r.latency_s for r in detected], np.mean),
        "trials": len(results),
        "detected": len(detected),
        "arm_correct": sum(r.arm_correct for r in detected),
    }


def summarize(results: Sequence[TrialResult], hold_s: float, fps: float = 30.0) -> dict[str, Any]:
    """``{"directions": {name: figures}, "overall": figures, "targets": {...}}``.

    The detection target is the issue's "hold time plus at most one frame of latency from the
    recognizer": the mean latency beyond an ideal recognizer on the same frames (see
    :mod:`app.evaluation.protocol`) at most one frame period. ``mean_detection_s`` (from the
    hand's true band entry) adds the sensor's sampling to that: on average half a frame.
    """
    directions = {
        name: group_figures([r for r in results if r.direction == name])
        for name in DIRECTIONS
        if any(r.direction == name for r in results)
    }
    overall = group_figures(results)
    mean_error = overall["mean_error_deg"]
    recognizer_error = overall["mean_recognizer_error_deg"]
    mean_latency = overall["mean_latency_s"]
    return {
        "directions": directions,
        "overall": overall,
        "targets": {
            "paper_mean_error_deg": PAPER_OVERALL_MEAN_DEG,
            "mean_error_below_paper": mean_error is not None
            and mean_error < PAPER_OVERALL_MEAN_DEG,
            "goal_error_deg": GOAL_MEAN_ERROR_DEG,
            "error_below_goal": mean_error is not None and mean_error < GOAL_MEAN_ERROR_DEG,
            "recognizer_error_below_goal": recognizer_error is not None
            and recognizer_error < GOAL_MEAN_ERROR_DEG,
            "hold_s": hold_s,
            "latency_limit_s": round(1.0 / fps, 4),
            "latency_within_limit": mean_latency is not None and mean_latency <= 1.0 / fps + 1e-9,
        },
    }
