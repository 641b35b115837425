"""Measuring sensor jitter on a recording, the same way for real and synthetic data.

Jitter is estimated from the second difference of each joint's track, x[t+1] − 2x[t] + x[t−1]:
for white noise of standard deviation σ per axis its variance is 6σ², while a person's smooth
motion contributes only its acceleration × dt² (about 1 mm for 1 m/s² at 30 Hz). A median absolute
deviation (×1.4826) instead of a standard deviation keeps the fast parts of a movement from
inflating the estimate. Using one estimator for the NTU samples and for the sensor model's output
is what makes "the synthetic jitter matches the real one" a testable statement.

Whether the noise is white shows in the second difference's lag-1 autocorrelation
(:attr:`JitterReport.d2_lag1`): exactly −2/3 for white noise, higher for noise the sensor
smoothed. Kinect v2 data sits between −0.6 and −0.4 (even for a still torso, so it is the SDK's
smoothing, not motion); the sensor model reproduces it with moving-average noise
e[t] + a·e[t−1], whose coefficient ``a`` follows from that autocorrelation
(:func:`ma1_from_d2_lag1`).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from app.pipeline.skeleton import INFERRED, NUM_JOINTS, TRACKED, Frame, Joint

#: Joint groups that share one noise level: the Kinect's error grows towards the extremities.
JOINT_GROUPS: dict[str, tuple[Joint, ...]] = {
    "torso": (
        Joint.SpineBase, Joint.SpineMid, Joint.SpineShoulder, Joint.Neck, Joint.ShoulderLeft,
        Joint.ShoulderRight, Joint.HipLeft, Joint.HipRight,
    ),
    "head": (Joint.Head,),
    "elbows": (Joint.ElbowLeft, Joint.ElbowRight),
    "hands": (Joint.WristLeft, Joint.WristRight, Joint.HandLeft, Joint.HandRight),
    "fingers": (Joint.HandTipLeft, Joint.HandTipRight, Joint.ThumbLeft, Joint.ThumbRight),
    "legs": (
        Joint.KneeLeft, Joint.KneeRight, Joint.AnkleLeft, Joint.AnkleRight, Joint.FootLeft,
        Joint.FootRight,
    ),
}  # fmt: skip
GROUP_OF_JOINT: tuple[str, ...] = tuple(
    next(g for g, joints in JOINT_GROUPS.items() if j in joints) for j in Joint
)


def robust_sigma_from_second_difference(d2: np.ndarray) -> float:
    """Per-axis σ of white noise from its second differences (any shape), robustly."""
    d2 = np.asarray(d2, dtype=np.float64).ravel()
    d2 = d2[np.isfinite(d2)]
    if d2.size < 3:
        return float("nan")
    mad = float(np.median(np.abs(d2 - np.median(d2))))
    return 1.4826 * mad / np.sqrt(6.0)


#: The lag-1 autocorrelation of the second difference of white noise.
WHITE_D2_LAG1 = -2.0 / 3.0


def _ma1_d2_kernel(a: float) -> np.ndarray:
    """Second difference of MA(1) noise e[t] + a·e[t−1], as a kernel on the white e."""
    return np.convolve([1.0, -2.0, 1.0], [1.0, a])


def ma1_d2_variance(a: float) -> float:
    """Variance of the second difference of e[t] + a·e[t−1] for unit-variance white e."""
    k = _ma1_d2_kernel(a)
    return float(np.dot(k, k))


def ma1_d2_lag1(a: float) -> float:
    """Lag-1 autocorrelation of that second difference: −2/3 at a = 0, −1/4 at a = 1."""
    k = _ma1_d2_kernel(a)
    return float(np.dot(k[:-1], k[1:]) / np.dot(k, k))


def ma1_from_d2_lag1(r1: float) -> float:
    """The moving-average coefficient ``a`` in [0, 1] whose noise shows lag-1 correlation r1."""
    if not np.isfinite(r1) or r1 <= WHITE_D2_LAG1:
        return 0.0
    if r1 >= ma1_d2_lag1(1.0):
        return 1.0
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if ma1_d2_lag1(mid) < r1:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def robust_lag1_correlation(series: list[np.ndarray]) -> float:
    """Median lag-1 autocorrelation over series, each clipped at 3 robust σ against motion."""
    values = []
    for s in series:
        s = s[np.isfinite(s)]
        if s.size < 10:
            continue
        s = s - np.median(s)
        scale = 1.4826 * float(np.median(np.abs(s)))
        if scale <= 0:
            continue
        s = np.clip(s, -3 * scale, 3 * scale)
        values.append(float(np.corrcoef(s[:-1], s[1:])[0, 1]))
    return float(np.median(values)) if values else float("nan")


@dataclass(frozen=True, slots=True)
class JitterReport:
    """What :func:`measure_jitter` found, per joint group."""

    #: Per-axis jitter σ in metres, per joint group (white-equivalent: |second difference|/√6).
    sigma_m: dict[str, float]
    #: Lag-1 autocorrelation of the second difference per group (white noise: −2/3).
    d2_lag1: dict[str, float]
    #: Fraction of joint observations reported as inferred (state 1), per group.
    inferred_fraction: dict[str, float]
    #: Fraction reported as not tracked (state 0 or absent), per group.
    untracked_fraction: dict[str, float]
    #: Mean length (frames) of a run of inferred frames of one joint.
    inferred_run_frames: float
    frames: int
    body_tracks: int
    per_joint_sigma_m: dict[str, float] = field(default_factory=dict)


def _tracks(frames: Iterable[Frame]) -> tuple[dict[str, list[tuple[np.ndarray, np.ndarray]]], int]:
    """Splits frames into per-body runs of consecutive frames."""
    runs: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
    count = 0
    for frame in frames:
        count += 1
        for body in frame.bodies:
            runs.setdefault(body.id, []).append((body.joints, body.tracking))
    return runs, count


def measure_jitter(frames: Iterable[Frame]) -> JitterReport:
    """Estimates per-group jitter and tracking statistics of a recording.

    Only triples of frames where the joint is fully tracked (state 2) enter the jitter estimate,
    since inferred joints are the sensor's guesses and follow their own error model.
    """
    runs, frame_count = _tracks(frames)
    d2_by_joint: list[list[np.ndarray]] = [[] for _ in range(NUM_JOINTS)]
    runs_by_joint: list[list[np.ndarray]] = [[] for _ in range(NUM_JOINTS)]
    states: list[np.ndarray] = []
    run_lengths: list[int] = []
    for track in runs.values():
        joints = np.stack([j for j, _ in track])  # (T, 25, 3)
        tracking = np.stack([s for _, s in track])  # (T, 25)
        states.append(tracking)
        if len(track) >= 3:
            d2 = joints[2:] - 2 * joints[1:-1] + joints[:-2]
            ok = (
                (tracking[2:] == TRACKED) & (tracking[1:-1] == TRACKED) & (tracking[:-2] == TRACKED)
            )
            for j in range(NUM_JOINTS):
                d2_by_joint[j].append(d2[ok[:, j], j])
                # For the autocorrelation, consecutive values only: untracked gaps become NaN.
                series = np.where(ok[:, j, None], d2[:, j], np.nan)
                runs_by_joint[j].extend(series[:, axis] for axis in range(3))
        inferred = tracking == INFERRED
        for j in range(NUM_JOINTS):
            column = inferred[:, j].astype(np.int8)
            edges = np.diff(np.concatenate([[0], column, [0]]))
            starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
            run_lengths.extend((ends - starts).tolist())
    all_states = np.concatenate(states) if states else np.zeros((0, NUM_JOINTS), np.int8)
    sigma: dict[str, float] = {}
    d2_lag1: dict[str, float] = {}
    inferred_fraction: dict[str, float] = {}
    untracked_fraction: dict[str, float] = {}
    per_joint: dict[str, float] = {}
    for j in Joint:
        parts = d2_by_joint[j]
        per_joint[j.name] = robust_sigma_from_second_difference(
            np.concatenate(parts) if parts else np.zeros(0)
        )
    for group, members in JOINT_GROUPS.items():
        idx = [int(j) for j in members]
        parts = [p for j in idx for p in d2_by_joint[j]]
        sigma[group] = robust_sigma_from_second_difference(
            np.concatenate(parts) if parts else np.zeros(0)
        )
        d2_lag1[group] = robust_lag1_correlation([s for j in idx for s in runs_by_joint[j]])
        column = all_states[:, idx]
        inferred_fraction[group] = float((column == INFERRED).mean()) if column.size else 0.0
        untracked_fraction[group] = float((column == 0).mean()) if column.size else 0.0
    return JitterReport(
        sigma_m=sigma,
        d2_lag1=d2_lag1,
        inferred_fraction=inferred_fraction,
        untracked_fraction=untracked_fraction,
        inferred_run_frames=float(np.mean(run_lengths)) if run_lengths else 0.0,
        frames=frame_count,
        body_tracks=len(runs),
        per_joint_sigma_m=per_joint,
    )
