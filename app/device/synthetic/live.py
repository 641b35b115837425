"""The live, interactive synthetic source: the default demo, played from the GUI.

An operator stands 2 m in front of the sensor; the GUI (through the server) sets where they point,
with which arm and where their speed hand is, triggers a gesture or holds one, adds and removes
passers-by and toggles the sensor model. Changes take effect smoothly: every arm move is a
minimum-jerk transition from wherever the arm is now, so retargeting mid-gesture looks natural
and the recognizer sees a plausible motion.

Frames are generated on demand at ``fps`` on the grid ``k / fps``; with ``realtime`` (the default)
:meth:`read` releases them at that rate of the injected clock. Controls may be called from any
thread.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from app.device.source import Clock, PulledSource, Sleep
from app.device.synthetic.body_model import BODY_PRESETS, Placement, Pose, Side, rest_hand_offset
from app.device.synthetic.motions import (
    ACTION_KINDS,
    EverydayAction,
    Sway,
    Walk,
    minimum_jerk,
    other_side,
    pointing_offset,
    slerp_offset,
    speed_hand_offset,
)
from app.device.synthetic.person import SyntheticPerson, in_view
from app.device.synthetic.sensor_model import SensorModel, SensorNoise
from app.pipeline.skeleton import Body, Frame


@dataclass(slots=True)
class ArmTrack:
    """One hand's offset over time: a minimum-jerk move from ``start`` to ``end``."""

    start: np.ndarray
    end: np.ndarray
    t_start: float = 0.0
    duration_s: float = 0.0

    def at(self, t: float) -> np.ndarray:
        if self.duration_s <= 0 or t >= self.t_start + self.duration_s:
            return self.end
        if t <= self.t_start:
            return self.start
        return slerp_offset(
            self.start, self.end, minimum_jerk((t - self.t_start) / self.duration_s)
        )

    def move(self, t: float, target: np.ndarray, duration_s: float, delay_s: float = 0.0) -> None:
        """Retargets from the current position, starting after ``delay_s``."""
        self.start = self.at(t)
        self.end = np.asarray(target, dtype=np.float64)
        self.t_start = t + delay_s
        self.duration_s = duration_s


@dataclass(slots=True)
class PasserBy:
    """Someone walking back and forth across the room, in and out of the sensor's view."""

    person: SyntheticPerson
    walk: Walk
    t_start: float

    def body_at(self, t: float) -> Body | None:
        period = self.walk.duration_s
        local = (t - self.t_start) % (2 * period)
        walk = self.walk if local < period else Walk(self.walk.end, self.walk.start,
                                                      self.walk.speed_m_s)  # fmt: skip
        local = local % period
        body = self.person.body(walk, local, t)
        return body if in_view(body.joints) else None


class LiveSyntheticSource(PulledSource):
    """A synthetic operator controlled live; see the module docstring."""

    def __init__(
        self,
        fps: float = 30.0,
        noise: bool = True,
        seed: int = 0,
        realtime: bool = True,
        body: str = "medium",
        raise_s: float = 0.9,
        lower_s: float = 0.8,
        clock: Clock | None = None,
        sleep: Sleep | None = None,
    ) -> None:
        super().__init__("synthetic", realtime=realtime, clock=clock, sleep=sleep)
        if body not in BODY_PRESETS:
            raise ValueError(f"unknown body {body!r}; expected one of {', '.join(BODY_PRESETS)}")
        self.fps = fps
        self.seed = seed
        self.raise_s = raise_s
        self.lower_s = lower_s
        self.operator = SyntheticPerson(
            "operator", BODY_PRESETS[body], Placement(), Sway(seed=seed)
        )
        self._sensor = SensorModel(SensorNoise(), seed)
        self._noise = noise
        self._k = 0
        shape, placement = self.operator.shape, self.operator.placement
        self._arms: dict[Side, ArmTrack] = {
            side: ArmTrack(rest_hand_offset(shape, placement, side),
                           rest_hand_offset(shape, placement, side))
            for side in ("left", "right")
        }  # fmt: skip
        self._heading = 0.0
        self._arm: Side = "right"
        self._speed_height: float | None = 0.0
        self._pointing = False
        self._lower_at: float | None = None
        self._action: tuple[EverydayAction, float] | None = None
        self._passers: dict[str, PasserBy] = {}
        self._passer_ids = itertools.count(1)

    # -- controls (any thread) -------------------------------------------------------------------
    @property
    def t(self) -> float:
        """The stream time of the next frame."""
        return self._k / self.fps

    def set_heading(self, heading_deg: float) -> None:
        """Where the operator points (map degrees clockwise from north); moves a live arm."""
        if not math.isfinite(heading_deg):
            raise ValueError(f"heading must be finite, got {heading_deg}")
        with self._lock:
            self._heading = float(heading_deg)
            if self._pointing:
                self._arms[self._arm].move(self.t, self._point_target(), 0.5)

    def set_arm(self, arm: Side) -> None:
        """Which arm points; switching mid-gesture lowers one arm and raises the other."""
        if arm not in ("left", "right"):
            raise ValueError(f"arm must be 'left' or 'right', got {arm!r}")
        with self._lock:
            if arm == self._arm:
                return
            self._arm = arm
            if self._pointing:
                self._raise(self.t)

    def set_speed_hand_height(self, height_rel_head_m: float | None) -> None:
        """Equation 2's H for the other hand (m above the head); None lets it hang."""
        if height_rel_head_m is not None and not math.isfinite(height_rel_head_m):
            raise ValueError(f"speed hand height must be finite, got {height_rel_head_m}")
        with self._lock:
            self._speed_height = height_rel_head_m
            if self._pointing:
                self._arms[other_side(self._arm)].move(self.t, self._speed_target(), 0.6)

    def trigger_gesture(self, hold_s: float = 2.0) -> None:
        """Raise, hold for ``hold_s`` (beyond the raise), lower: one complete gesture."""
        with self._lock:
            t = self.t
            if not self._pointing:
                self._raise(t)
            self._lower_at = t + self.raise_s + hold_s

    def start_pointing(self) -> None:
        """Raise the arm and keep pointing until :meth:`stop_pointing`."""
        with self._lock:
            if not self._pointing:
                self._raise(self.t)
            self._lower_at = None

    def stop_pointing(self) -> None:
        with self._lock:
            if self._pointing:
                self._lower(self.t)

    def perform_action(self, kind: str, duration_s: float = 6.0) -> None:
        """An everyday action that is *not* pointing (clapping, reading, waving, ...), once.

        For showing what the robust preset rejects; it ends any gesture in progress.
        """
        if kind not in ACTION_KINDS:
            raise ValueError(f"unknown action {kind!r}; expected one of {', '.join(ACTION_KINDS)}")
        if not 0 < duration_s <= 60:
            raise ValueError(f"duration must be in (0, 60] s, got {duration_s}")
        with self._lock:
            self._pointing = False
            self._lower_at = None
            self._action = (EverydayAction(kind, duration_s), self.t)  # type: ignore[arg-type]

    def set_noise(self, enabled: bool) -> None:
        """Switches the Kinect sensor model on or off."""
        with self._lock:
            self._noise = bool(enabled)

    def add_passer_by(self, z_m: float | None = None, speed_m_s: float = 1.0) -> str:
        """Adds someone walking across the view (behind the operator by default); returns its id."""
        with self._lock:
            n = next(self._passer_ids)
            rng = np.random.default_rng((self.seed, n))
            body_id = f"passer-{n}"
            z = float(z_m if z_m is not None else rng.uniform(2.8, 3.8))
            shape = BODY_PRESETS[str(rng.choice(["small", "medium", "tall", "broad"]))]
            person = SyntheticPerson(body_id, shape, Placement(z_m=z), Sway(seed=self.seed + n))
            self._passers[body_id] = PasserBy(
                person, Walk((-3.5, z), (3.5, z), speed_m_s), self.t - rng.uniform(0.0, 2.0)
            )
            return body_id

    def remove_passer_by(self, body_id: str | None = None) -> str | None:
        """Removes one passer-by (the latest when ``body_id`` is None); returns its id."""
        with self._lock:
            if not self._passers:
                return None
            key = body_id if body_id is not None else next(reversed(self._passers))
            if key not in self._passers:
                raise KeyError(f"no passer-by {key!r}; present: {', '.join(self._passers)}")
            del self._passers[key]
            return key

    def controls(self) -> dict[str, Any]:
        """The current control values, for the GUI to show."""
        with self._lock:
            return {
                "heading_deg": self._heading,
                "arm": self._arm,
                "speed_hand_height_m": self._speed_height,
                "pointing": self._pointing,
                "noise": self._noise,
                "passers_by": list(self._passers),
                "action": self._action[0].kind if self._action else None,
                "t": self.t,
            }

    # -- generation ------------------------------------------------------------------------------
    def _point_target(self) -> np.ndarray:
        return pointing_offset(self.operator.shape, self._heading)

    def _speed_target(self) -> np.ndarray:
        side = other_side(self._arm)
        if self._speed_height is None:
            return rest_hand_offset(self.operator.shape, self.operator.placement, side)
        offset, _ = speed_hand_offset(
            self.operator.shape, self.operator.placement, side, self._speed_height
        )
        return offset

    def _raise(self, t: float) -> None:
        if self._action is not None:  # a gesture interrupts an everyday action
            self._action = None
            for side, track in self._arms.items():
                rest = rest_hand_offset(self.operator.shape, self.operator.placement, side)
                track.start = track.end = rest
                track.duration_s = 0.0
        self._pointing = True
        self._arms[self._arm].move(t, self._point_target(), self.raise_s)
        self._arms[other_side(self._arm)].move(
            t, self._speed_target(), self.raise_s, delay_s=0.5 * self.raise_s
        )

    def _lower(self, t: float) -> None:
        self._pointing = False
        self._lower_at = None
        for side, track in self._arms.items():
            rest = rest_hand_offset(self.operator.shape, self.operator.placement, side)
            track.move(t, rest, self.lower_s)

    def _next(self) -> Frame:
        with self._lock:
            while True:
                t = self.t
                self._k += 1
                if self._lower_at is not None and t >= self._lower_at:
                    self._lower(t)
                pose = self._action_pose(t) or Pose(
                    left_hand=self._arms["left"].at(t), right_hand=self._arms["right"].at(t)
                )
                bodies = [self.operator.body(_Fixed(pose), 0.0, t)]
                for passer in self._passers.values():
                    body = passer.body_at(t)
                    if body is not None:
                        bodies.append(body)
                frame = Frame(t, tuple(bodies))
                if not self._noise:
                    return frame
                noisy = self._sensor.apply(frame)
                if noisy is not None:
                    return noisy
                self._counts.dropped += 1

    def _action_pose(self, t: float) -> Pose | None:
        """The running everyday action's pose; when it ends the arms rest where they hang."""
        if self._action is None:
            return None
        action, start = self._action
        if t - start >= action.duration_s:
            self._action = None
            for side, track in self._arms.items():
                rest = rest_hand_offset(self.operator.shape, self.operator.placement, side)
                track.start = track.end = rest
                track.duration_s = 0.0
            return None
        return action.pose(t - start, self.operator.shape, self.operator.placement)

    def _detail(self) -> dict[str, Any]:
        return self.controls()


@dataclass(frozen=True, slots=True)
class _Fixed:
    """A motion that is one pose, so the live arms go through the person's renderer."""

    value: Pose
    duration_s: float = 0.0

    def pose(self, t: float, shape: Any, placement: Any) -> Pose:
        return self.value
