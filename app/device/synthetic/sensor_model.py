"""A model of a Kinect v2's imperfections, applied to clean synthetic frames.

What it adds, all drawn from one seeded numpy Generator so a scenario renders identically every
time:

- **jitter**: Gaussian noise per joint and axis, with a size per joint group, optionally smoothed
  like the Kinect SDK's output (moving-average noise e[t] + a·e[t−1];
  :meth:`SensorNoise.kinect_smoothed`). The defaults (size, and the smoothing when enabled)
  are what :func:`app.device.jitter.measure_jitter` finds on the five NTU RGB+D samples
  (docs/device.md), so the synthetic data is as noisy as real Kinect v2 data *by the same
  estimator*;
- **bias**: a constant per-body, per-joint offset (the skeleton fit's systematic error, which a
  filter cannot remove); not measurable without ground truth, so an assumption (1 cm);
- **inferred joints**: per joint a two-state Markov chain (tracked ↔ inferred) with the group's
  stationary fraction and mean episode length; inferred joints get an extra error;
- **untracked joints** (NaN, state 0), **dropped frames** and **timestamp jitter**;
- optionally a **tilted sensor** (``pitch_deg``, ``roll_deg``): real sensors are rarely level
  (NTU RGB+D's setup 1 is pitched down 10–17°).

:meth:`SensorModel.apply` is stateful (bias per body, Markov state per joint); use one model per
stream and reset it (or make a new one) to reproduce a stream.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field, replace

import numpy as np

from app.device.jitter import GROUP_OF_JOINT, JOINT_GROUPS, ma1_d2_variance
from app.pipeline.leveling import leveling_rotation, up_from_angles
from app.pipeline.skeleton import INFERRED, NOT_TRACKED, NUM_JOINTS, TRACKED, Body, Frame

#: Per-axis jitter σ (m) per joint group, measured on the NTU samples (pooled, 447 frames).
MEASURED_JITTER_M: dict[str, float] = {
    "torso": 0.00034,
    "head": 0.00035,
    "elbows": 0.00069,
    "hands": 0.0034,
    "fingers": 0.0079,
    "legs": 0.00069,
}
#: Moving-average coefficient of the jitter per group, fitted to the NTU samples' second-difference
#: autocorrelation (0 would be white noise).
MEASURED_JITTER_SMOOTHING: dict[str, float] = {
    "torso": 0.52,
    "head": 0.46,
    "elbows": 0.52,
    "hands": 0.42,
    "fingers": 0.19,
    "legs": 0.41,
}
#: Fraction of frames each group is reported inferred in the NTU samples. Those actions keep the
#: hands in front of the body (occluded), so this is a pessimistic rate.
MEASURED_INFERRED_FRACTION: dict[str, float] = {
    "torso": 0.04,
    "head": 0.0,
    "elbows": 0.20,
    "hands": 0.30,
    "fingers": 0.08,
    "legs": 0.08,
}
MEASURED_INFERRED_RUN_FRAMES = 7.4


def _default_jitter() -> dict[str, float]:
    return dict(MEASURED_JITTER_M)


def _default_smoothing() -> dict[str, float]:
    # Kinect's skeleton jitter is not white: the NTU samples show it smoothed in time.
    return dict(MEASURED_JITTER_SMOOTHING)


def _clear_view_inferred() -> dict[str, float]:
    # An operator pointing in the open occludes far less than NTU's actions do.
    return {g: f / 10.0 for g, f in MEASURED_INFERRED_FRACTION.items()}


@dataclass(frozen=True, slots=True)
class SensorNoise:
    """How imperfect the simulated sensor is. ``SensorNoise()`` is a Kinect v2 in clear view."""

    #: Per-axis jitter σ (m) per group, as the second-difference estimator measures it.
    jitter_m: dict[str, float] = field(default_factory=_default_jitter)
    #: Moving-average coefficient a in [0, 1] per group (0: white noise); the default is
    #: MEASURED_JITTER_SMOOTHING, what the NTU samples show.
    jitter_smoothing: dict[str, float] = field(default_factory=_default_smoothing)
    bias_m: float = 0.01
    inferred_fraction: dict[str, float] = field(default_factory=_clear_view_inferred)
    inferred_run_frames: float = MEASURED_INFERRED_RUN_FRAMES
    #: Extra per-axis error (σ, m) of an inferred joint: the sensor is guessing.
    inferred_error_m: float = 0.015
    #: Probability per joint and frame that a joint is not delivered at all.
    untracked_prob: float = 0.0
    drop_prob: float = 0.005
    timestamp_jitter_s: float = 0.001

    @classmethod
    def none(cls) -> SensorNoise:
        """A perfect sensor: frames pass unchanged (useful to switch noise off live)."""
        return cls(
            jitter_m={g: 0.0 for g in JOINT_GROUPS},
            jitter_smoothing={g: 0.0 for g in JOINT_GROUPS},
            bias_m=0.0,
            inferred_fraction={g: 0.0 for g in JOINT_GROUPS},
            inferred_error_m=0.0,
            untracked_prob=0.0,
            drop_prob=0.0,
            timestamp_jitter_s=0.0,
        )

    @classmethod
    def kinect_smoothed(cls) -> SensorNoise:
        """The default: the jitter smoothed in time as measured on the NTU samples."""
        return cls(jitter_smoothing=dict(MEASURED_JITTER_SMOOTHING))

    @classmethod
    def white(cls) -> SensorNoise:
        """The default's jitter sizes, but white (independent from frame to frame)."""
        return cls(jitter_smoothing={g: 0.0 for g in JOINT_GROUPS})

    @classmethod
    def ntu(cls) -> SensorNoise:
        """Everything as measured on the NTU samples: smoothed jitter, occlusion-heavy inferred
        rates."""
        return cls(
            jitter_smoothing=dict(MEASURED_JITTER_SMOOTHING),
            inferred_fraction=dict(MEASURED_INFERRED_FRACTION),
        )

    def scaled(self, factor: float) -> SensorNoise:
        """Jitter, bias and inferred error multiplied by ``factor`` (for sweeps)."""
        return replace(
            self,
            jitter_m={g: s * factor for g, s in self.jitter_m.items()},
            bias_m=self.bias_m * factor,
            inferred_error_m=self.inferred_error_m * factor,
        )

    def per_joint(self, values: dict[str, float]) -> np.ndarray:
        return np.array([values.get(GROUP_OF_JOINT[j], 0.0) for j in range(NUM_JOINTS)])


class SensorModel:
    """Applies :class:`SensorNoise` to a stream of clean frames, reproducibly from ``seed``."""

    def __init__(
        self,
        noise: SensorNoise | None = None,
        seed: int = 0,
        pitch_deg: float = 0.0,
        roll_deg: float = 0.0,
    ) -> None:
        """``pitch_deg`` / ``roll_deg`` tilt the simulated sensor (the conventions of
        :mod:`app.pipeline.leveling`: pitch positive nose-down, roll positive clockwise seen from
        behind); the clean frames are in a level sensor's space and come out in the tilted one's.
        """
        self.noise = noise or SensorNoise()
        self.seed = seed
        self.pitch_deg, self.roll_deg = pitch_deg, roll_deg
        self._to_camera: np.ndarray | None = None
        if pitch_deg or roll_deg:
            # leveling_rotation maps the camera's view of up onto +Y; its transpose tilts.
            self._to_camera = leveling_rotation(up_from_angles(pitch_deg, roll_deg)).T
        self.reset()

    def reset(self) -> None:
        """Starts the stream over: same seed, same noise."""
        self._rng = np.random.default_rng(self.seed)
        self._bias: dict[str, np.ndarray] = {}
        self._inferred: dict[str, np.ndarray] = {}
        self._previous_e: dict[str, np.ndarray] = {}
        self._last_t = -np.inf
        self._smoothing = np.clip(self.noise.per_joint(self.noise.jitter_smoothing), 0.0, 1.0)
        # Scale the smoothed noise so the second-difference estimator sees exactly jitter_m.
        d2_variance = np.array([ma1_d2_variance(float(a)) for a in self._smoothing])
        self._sigma = self.noise.per_joint(self.noise.jitter_m) * np.sqrt(6.0 / d2_variance)
        fraction = np.clip(self.noise.per_joint(self.noise.inferred_fraction), 0.0, 0.95)
        run = max(self.noise.inferred_run_frames, 1.0)
        self._p_leave = np.full(NUM_JOINTS, 1.0 / run)
        # Stationary fraction f of a two-state chain: p_enter = f * p_leave / (1 - f).
        self._p_enter = fraction * self._p_leave / (1.0 - fraction)

    def apply(self, frame: Frame) -> Frame | None:
        """The frame as the sensor would deliver it, or None when the frame is dropped."""
        rng = self._rng
        noise = self.noise
        dropped = noise.drop_prob > 0 and rng.random() < noise.drop_prob
        bodies = tuple(self._body(body) for body in frame.bodies)
        t = frame.t
        if noise.timestamp_jitter_s > 0:
            jitter = float(np.clip(rng.normal(0.0, noise.timestamp_jitter_s), -0.01, 0.01))
            t = max(t + jitter, 0.0) if frame.t >= 0 else t + jitter
        if dropped:
            return None
        t = max(t, self._last_t + 1e-6)
        self._last_t = t
        return Frame(t, bodies)

    def apply_all(self, frames: Iterable[Frame]) -> Iterator[Frame]:
        for frame in frames:
            out = self.apply(frame)
            if out is not None:
                yield out

    def _body(self, body: Body) -> Body:
        rng = self._rng
        noise = self.noise
        if body.id not in self._bias:
            self._bias[body.id] = rng.normal(0.0, noise.bias_m, (NUM_JOINTS, 3))
            self._inferred[body.id] = np.zeros(NUM_JOINTS, bool)
            if self._smoothing.any():  # white noise keeps the random stream of earlier versions
                self._previous_e[body.id] = rng.normal(0.0, 1.0, (NUM_JOINTS, 3))
        inferred = self._inferred[body.id]
        u = rng.random(NUM_JOINTS)
        inferred[:] = np.where(inferred, u >= self._p_leave, u < self._p_enter)
        joints = body.joints if self._to_camera is None else body.joints @ self._to_camera.T
        joints = joints + self._bias[body.id]
        e = rng.normal(0.0, 1.0, (NUM_JOINTS, 3))
        if body.id in self._previous_e:
            smoothed = e + self._smoothing[:, None] * self._previous_e[body.id]
            self._previous_e[body.id] = e
            e = smoothed
        joints = joints + e * self._sigma[:, None]
        if noise.inferred_error_m > 0:
            extra = rng.normal(0.0, noise.inferred_error_m, (NUM_JOINTS, 3))
            joints = joints + extra * inferred[:, None]
        tracking = np.where(inferred, INFERRED, TRACKED).astype(np.int8)
        tracking = np.minimum(tracking, body.tracking)
        if noise.untracked_prob > 0:
            lost = rng.random(NUM_JOINTS) < noise.untracked_prob
            joints[lost] = np.nan
        joints[body.tracking == NOT_TRACKED] = np.nan
        return Body.from_arrays(body.id, joints, tracking)
