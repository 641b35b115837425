"""Leveling: measure the skeleton against the world's vertical, not the sensor's Y axis.

Real sensors are rarely level. In NTU RGB+D's setup 1 the cameras are pitched down by 10–17°: a
standing person's spine leans that far toward the camera in camera space, and the same pointing
gesture seen by three cameras at once measures +7°, +9° and +16° of elevation. The paper's
"hand at shoulder height" in camera Y silently assumes a level sensor.

The sensor's tilt is two angles (yaw does not matter for heights):

- ``pitch_deg``: positive when the sensor is pitched *down* (nose toward the floor); the world's
  up then leans toward the sensor in camera space (−Z);
- ``roll_deg``: positive when the sensor is rolled clockwise as seen from behind it; the world's
  up then leans toward camera +X (the sensor's left).

The world's up in camera space is ``normalize(tan(roll), 1, −tan(pitch))``, so
``pitch = atan2(−u_z, u_y)`` and ``roll = atan2(u_x, u_y)`` exactly.

:class:`TiltEstimator` estimates the up vector from what the sensor sees: the spines
(SpineBase → SpineShoulder) of standing people, averaged over time. A standing person's spine is
within a few degrees of vertical; it is the most stable whole-body axis the Kinect reports (on
the real NTU clips its per-clip spread is 1–2°, where the legs and the ankles swing by 5–25° as
soon as someone sits, kneels or is partly occluded). Samples are rejected when the spine is
not tracked, has an implausible length, leans more than ``MAX_TILT_DEG`` from the camera's Y (a
sensor on its side, a person lying down), or once an estimate exists, lies more than
``OUTLIER_DEG`` from it (someone bending over, sitting down, a body-tracking glitch). The estimate
is an exponentially weighted mean of unit vectors with a time constant of ``TIME_CONSTANT_S``,
so one person bending for a few seconds barely moves it, and it follows a sensor that is moved.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from app.config import SensorConfig
from app.pipeline.skeleton import TRACKED, Joint

#: Spines leaning further than this from camera Y are not taken for standing people.
MAX_TILT_DEG = 35.0
#: Once an estimate exists, spine samples further than this from it are outliers.
OUTLIER_DEG = 12.0
#: Averaging time constant (s) of the estimate.
TIME_CONSTANT_S = 20.0
#: Seconds of accepted spine samples before the estimate replaces the configured pose.
MIN_EVIDENCE_S = 0.3
#: Plausible SpineBase → SpineShoulder lengths (m) of an adult.
SPINE_LENGTH_M = (0.25, 0.85)

_SPINE_BASE = int(Joint.SpineBase)
_SPINE_SHOULDER = int(Joint.SpineShoulder)
_MIN_COS_TILT = math.cos(math.radians(MAX_TILT_DEG))
_MIN_COS_OUTLIER = math.cos(math.radians(OUTLIER_DEG))
#: The rotation is recomputed when the up it was made for moves by more than ~0.1°.
_REUSE_COS = math.cos(math.radians(0.1))


def up_from_angles(pitch_deg: float, roll_deg: float) -> tuple[float, float, float]:
    """The world's up as a unit vector in camera space, for a sensor pitched and rolled so."""
    x, z = math.tan(math.radians(roll_deg)), -math.tan(math.radians(pitch_deg))
    norm = math.sqrt(x * x + 1.0 + z * z)
    return x / norm, 1.0 / norm, z / norm


def angles_from_up(up: tuple[float, float, float] | np.ndarray) -> tuple[float, float]:
    """``(pitch_deg, roll_deg)`` of a sensor that sees the world's up as ``up``."""
    return (
        math.degrees(math.atan2(-float(up[2]), float(up[1]))),
        math.degrees(math.atan2(float(up[0]), float(up[1]))),
    )


def leveling_rotation(up: tuple[float, float, float] | np.ndarray) -> np.ndarray:
    """The smallest rotation taking ``up`` (camera space) onto camera +Y.

    It turns about the horizontal axis ``up × Y`` only, so it never changes the sensor's yaw:
    a level sensor's top view is unchanged and a tilted one's is straightened (Rodrigues).
    """
    u = np.asarray(up, dtype=np.float64)
    u = u / np.linalg.norm(u)
    axis = np.array([-u[2], 0.0, u[0]])  # u × (0, 1, 0)
    s = float(np.linalg.norm(axis))
    c = float(u[1])
    if s < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    k = axis / s
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + s * kx + (1.0 - c) * (kx @ kx)


@dataclass(slots=True)
class TiltEstimator:
    """Running estimate of the world's up in camera space from standing people's spines.

    Plain floats, not numpy: it runs once per frame and numpy's per-call overhead on 3-vectors
    would cost more than the arithmetic.
    """

    time_constant_s: float = TIME_CONSTANT_S
    _sx: float = 0.0
    _sy: float = 0.0
    _sz: float = 0.0
    _evidence_s: float = 0.0
    _last_t: float | None = None
    _up: tuple[float, float, float] | None = None
    samples: int = 0
    rejected: int = 0

    @property
    def up(self) -> tuple[float, float, float] | None:
        """The estimate once there is enough evidence for it, else ``None``."""
        return self._up if self._evidence_s >= MIN_EVIDENCE_S else None

    def angles(self) -> tuple[float, float] | None:
        """``(pitch_deg, roll_deg)`` of the estimate, or ``None`` without one."""
        up = self.up
        return None if up is None else angles_from_up(up)

    def reset(self) -> None:
        self._sx = self._sy = self._sz = self._evidence_s = 0.0
        self._last_t = self._up = None
        self.samples = self.rejected = 0

    def observe(self, t: float, spines: list[tuple[list[float], list[float]]]) -> None:
        """Adds one frame's spines: ``(SpineBase, SpineShoulder)`` positions of plausible bodies."""
        dt = 0.0 if self._last_t is None else max(0.0, t - self._last_t)
        self._last_t = t
        up = self._up if self._evidence_s >= MIN_EVIDENCE_S else None
        ex, ey, ez = up if up is not None else (0.0, 0.0, 0.0)
        shortest, longest = SPINE_LENGTH_M
        fx = fy = fz = 0.0
        accepted = 0
        for base, top in spines:  # every plausible body, every frame: locals only
            dx, dy, dz = top[0] - base[0], top[1] - base[1], top[2] - base[2]
            length = math.sqrt(dx * dx + dy * dy + dz * dz)
            if not shortest <= length <= longest:
                continue
            ux, uy, uz = dx / length, dy / length, dz / length
            if uy < _MIN_COS_TILT:
                continue
            if up is not None and ux * ex + uy * ey + uz * ez < _MIN_COS_OUTLIER:
                continue
            fx, fy, fz = fx + ux, fy + uy, fz + uz
            accepted += 1
        self.rejected += len(spines) - accepted
        if not accepted:
            return
        decay = math.exp(-dt / self.time_constant_s) if dt > 0.0 else 1.0
        n = float(accepted)
        self._sx = self._sx * decay + fx / n
        self._sy = self._sy * decay + fy / n
        self._sz = self._sz * decay + fz / n
        if self.samples:
            self._evidence_s += dt
        self.samples += accepted
        norm = math.sqrt(self._sx * self._sx + self._sy * self._sy + self._sz * self._sz)
        if norm > 0.0:
            self._up = (self._sx / norm, self._sy / norm, self._sz / norm)


def spines_of(
    joints: np.ndarray, states: list[list[int]], rejected: list[str | None]
) -> list[tuple[list[float], list[float]]]:
    """The camera-space (SpineBase, SpineShoulder) of every plausible body (``rejected`` is
    ``None``) whose two spine joints are really tracked; ``joints`` is ``(B, 25, 3)``,
    ``states`` and ``rejected`` one per body."""
    bases, tops = joints[:, _SPINE_BASE].tolist(), joints[:, _SPINE_SHOULDER].tolist()
    return [
        (base, top)
        for base, top, body_states, reason in zip(bases, tops, states, rejected, strict=True)
        if reason is None
        and body_states[_SPINE_BASE] == TRACKED
        and body_states[_SPINE_SHOULDER] == TRACKED
        and not math.isnan(base[0] + top[0])
    ]


@dataclass(slots=True)
class Leveler:
    """The sensor-wide leveling state of one recognizer: the tilt estimate and its rotation."""

    tilt: TiltEstimator = field(default_factory=TiltEstimator)
    up: tuple[float, float, float] | None = None
    """The up the current rotation was made for (``None``: joints are not rotated)."""
    rotation: np.ndarray | None = None
    """Camera space → levelled space; ``None`` when no leveling applies."""
    to_sensor: list[list[float]] | None = None
    """Levelled → camera space (the transpose), as row lists for scalar code."""

    def reset(self) -> None:
        self.tilt.reset()
        self.up = self.rotation = self.to_sensor = None

    def angles(self) -> tuple[float, float] | None:
        """``(pitch_deg, roll_deg)`` skeletons are levelled by now; ``None``: not levelled."""
        return None if self.up is None else angles_from_up(self.up)

    def update(
        self, t: float, sensor: SensorConfig, spines: list[tuple[list[float], list[float]]]
    ) -> np.ndarray | None:
        """Feeds one frame's spines (auto mode) and returns the rotation to apply, if any."""
        up: tuple[float, float, float] | None = None
        if sensor.level == "auto":
            if spines:
                self.tilt.observe(t, spines)
            up = self.tilt.up
        if up is None and sensor.level != "off" and (sensor.pitch_deg or sensor.roll_deg):
            up = up_from_angles(sensor.pitch_deg, sensor.roll_deg)
        if up is None:
            self.up = self.rotation = self.to_sensor = None
            return None
        last = self.up
        if last is None or up[0] * last[0] + up[1] * last[1] + up[2] * last[2] < _REUSE_COS:
            self.up = up
            self.rotation = leveling_rotation(up)
            self.to_sensor = self.rotation.T.tolist()
        return self.rotation
