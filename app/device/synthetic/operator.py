"""The virtual operator: "person P points at heading H with arm A, speed hand at X", as frames.

This is the API the robot simulator and the evaluation use. Each call renders one gesture (raise,
hold, lower, with minimum-jerk timing) or an idle stretch into 30 Hz frames on the grid
``t0 + k / fps``, optionally through the sensor model, and returns the ground truth with it::

    op = VirtualOperator(noise=SensorNoise(), seed=1)
    g = op.point(45.0, t0=0.0, speed_hand_height_m=0.0)
    frames, truth = g.frames, g.truth        # truth.t_band_enter, truth.heading_deg, ...
    rest = op.idle(2.0, t0=g.t_next)         # continue the stream where the gesture ended

The sensor model is stateful across calls (one stream), so a sequence of calls renders like one
continuous recording.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from app.config import DetectionConfig
from app.device.synthetic.body_model import Side
from app.device.synthetic.motions import Idle, Motion, PointingMotion, speed_hand_offset
from app.device.synthetic.person import SyntheticPerson, frame_times
from app.device.synthetic.sensor_model import SensorModel, SensorNoise
from app.pipeline.skeleton import Frame

#: The recognizer's default shoulder-band tolerance (paper: 13 cm).
DEFAULT_TOLERANCE_M = 0.13


def wrap_deg(angle: float) -> float:
    """An angle in degrees wrapped into [−180, 180)."""
    return (angle + 180.0) % 360.0 - 180.0


def natural_arm(heading_deg: float, facing_deg: float = 0.0) -> Side:
    """The arm a person would point with: the right one for targets on their right."""
    return "right" if wrap_deg(heading_deg - facing_deg) >= 0.0 else "left"


@dataclass(frozen=True, slots=True)
class GestureTruth:
    """What a rendered pointing gesture really was, for scoring the recognizer against."""

    body_id: str
    arm: Side
    #: The heading the person meant (before aim error), degrees clockwise from north.
    intended_heading_deg: float
    #: The heading the arm actually points at: intended + aim error.
    heading_deg: float
    aim_error_deg: float
    #: The speed hand's achieved height above the head (m), or None when it hung down.
    speed_hand_height_m: float | None
    t_start: float
    #: When the pointing hand enters the shoulder band (continuous time, to 1 µs).
    t_band_enter: float
    #: The first frame time at which the hand is inside the band (what a sensor can see).
    t_band_enter_frame: float
    #: Lowering starts; the hand leaves the band at ``t_band_exit``.
    t_lower: float
    t_band_exit: float
    t_end: float
    tolerance_m: float

    def expected_detection_t(self, hold_s: float = 1.0, fps: float = 30.0) -> float:
        """The first frame at which a paper-style recognizer holding ``hold_s`` fires."""
        k = math.ceil((self.t_band_enter_frame + hold_s - self.t_start) * fps - 1e-6)
        return self.t_start + k / fps


@dataclass(frozen=True, slots=True)
class RenderedGesture:
    frames: list[Frame]
    truth: GestureTruth
    #: Where the next rendering should start to continue this stream (t0 + frames × 1/fps).
    t_next: float
    #: The motion rendered, for ground truth by other criteria (:func:`gesture_truth`).
    motion: PointingMotion | None = None


def band_offset(motion: PointingMotion, person: SyntheticPerson, t: float) -> float:
    """Pointing hand height minus shoulder height (m) at ``t`` into the motion."""
    pose = motion.pose(t, person.shape, person.placement)
    hand = pose.hand(motion.arm)
    assert hand is not None
    return float(hand[1])


def arm_elevation_deg(motion: PointingMotion, person: SyntheticPerson, t: float) -> float:
    """The pointing arm's true shoulder→hand angle above the horizontal at ``t`` (deg)."""
    pose = motion.pose(t, person.shape, person.placement)
    hand = pose.hand(motion.arm)
    assert hand is not None
    return math.degrees(math.atan2(float(hand[1]), math.hypot(float(hand[0]), float(hand[2]))))


def _inside_predicate(
    motion: PointingMotion,
    person: SyntheticPerson,
    tolerance_m: float,
    band: DetectionConfig | None,
) -> Callable[[float], bool]:
    """Whether the true arm is "raised to point" at ``t``, by the band ``band`` describes."""
    if band is None or band.criterion == "height":
        tolerance = tolerance_m if band is None else band.tolerance_m
        return lambda t: abs(band_offset(motion, person, t)) <= tolerance
    low, high = band.lowest_elevation_deg, band.max_elevation_deg
    return lambda t: low <= arm_elevation_deg(motion, person, t) <= high


def _crossing(f, lo: float, hi: float) -> float:  # type: ignore[no-untyped-def]
    """Bisection for the time where predicate ``f`` turns from False (lo) to True (hi)."""
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if f(mid):
            hi = mid
        else:
            lo = mid
        if hi - lo < 1e-7:
            break
    return hi


def gesture_truth(
    motion: PointingMotion,
    person: SyntheticPerson,
    t0: float,
    fps: float = 30.0,
    tolerance_m: float = DEFAULT_TOLERANCE_M,
    intended_heading_deg: float | None = None,
    band: DetectionConfig | None = None,
) -> GestureTruth:
    """Ground truth of a pointing motion started at ``t0``, from the motion itself.

    The "band" is the paper's ±``tolerance_m`` shoulder band, or, with ``band`` given, the
    criterion that detection config uses (its height band or its elevation band).
    """
    inside = _inside_predicate(motion, person, tolerance_m, band)
    raise_end = motion.raise_s
    lower_at = motion.raise_s + motion.hold_s
    if not inside(raise_end + 1e-9):
        where = (
            f"the ±{tolerance_m} m shoulder band"
            if band is None or band.criterion == "height"
            else f"the {band.lowest_elevation_deg}..{band.max_elevation_deg}° elevation band"
        )
        raise ValueError(
            f"elevation {motion.elevation_deg}° keeps the arm out of {where}: "
            "this gesture would never be detected"
        )
    steps = np.linspace(0.0, raise_end, 200)
    first = next(i for i, t in enumerate(steps) if inside(float(t)))
    enter = 0.0 if first == 0 else _crossing(inside, float(steps[first - 1]), float(steps[first]))
    end = motion.duration_s
    steps = np.linspace(lower_at, end, 200)
    last = next((i for i, t in enumerate(steps) if not inside(float(t))), None)
    exit_ = (
        end
        if last is None
        else _crossing(lambda t: not inside(t), float(steps[last - 1]), float(steps[last]))
    )
    times = frame_times(0.0, motion.duration_s, fps)
    enter_frame = next(float(t) for t in times if inside(float(t)))
    achieved = None
    if motion.speed_hand_height_m is not None:
        _, achieved = speed_hand_offset(
            person.shape, person.placement, motion.speed_arm, motion.speed_hand_height_m
        )
    intended = motion.heading_deg if intended_heading_deg is None else intended_heading_deg
    return GestureTruth(
        body_id=person.body_id,
        arm=motion.arm,
        intended_heading_deg=intended,
        heading_deg=motion.heading_deg,
        aim_error_deg=wrap_deg(motion.heading_deg - intended),
        speed_hand_height_m=achieved,
        t_start=t0,
        t_band_enter=t0 + enter,
        t_band_enter_frame=t0 + enter_frame,
        t_lower=t0 + lower_at,
        t_band_exit=t0 + exit_,
        t_end=t0 + end,
        tolerance_m=tolerance_m,
    )


class VirtualOperator:
    """One synthetic person rendering gestures and idle stretches into one frame stream."""

    def __init__(
        self,
        person: SyntheticPerson | None = None,
        fps: float = 30.0,
        noise: SensorNoise | None = None,
        seed: int = 0,
        tolerance_m: float = DEFAULT_TOLERANCE_M,
        pitch_deg: float = 0.0,
        roll_deg: float = 0.0,
        band: DetectionConfig | None = None,
    ) -> None:
        """``noise=None`` renders clean frames; pass ``SensorNoise()`` for a real-looking stream.

        ``pitch_deg`` / ``roll_deg`` tilt the simulated sensor (see :class:`SensorModel`);
        ``band`` is the criterion the ground truth's band entry and exit follow (default: the
        paper's ±``tolerance_m`` height band).
        """
        self.person = person or SyntheticPerson()
        self.fps = fps
        self.tolerance_m = tolerance_m
        self.band = band
        if noise is None and (pitch_deg or roll_deg):
            noise = SensorNoise.none()
        self.sensor = (
            SensorModel(noise, seed, pitch_deg=pitch_deg, roll_deg=roll_deg)
            if noise is not None
            else None
        )

    def render(
        self, motion: Motion | None, t0: float, duration_s: float | None = None
    ) -> list[Frame]:
        """Frames of any motion (None: idle) from ``t0``; sensor model applied if configured."""
        duration = duration_s if duration_s is not None else (motion.duration_s if motion else 0.0)
        frames = [
            Frame(float(t), (self.person.body(motion, float(t) - t0, float(t)),))
            for t in frame_times(t0, duration, self.fps)
        ]
        if self.sensor is None:
            return frames
        return list(self.sensor.apply_all(frames))

    def idle(self, duration_s: float, t0: float) -> list[Frame]:
        """Standing relaxed (arms down, postural sway) for ``duration_s`` from ``t0``."""
        return self.render(Idle(duration_s), t0)

    def next_t(self, t0: float, duration_s: float) -> float:
        """The first grid time after a rendering of ``duration_s`` from ``t0``."""
        return t0 + len(frame_times(0.0, duration_s, self.fps)) / self.fps

    def point(
        self,
        heading_deg: float,
        *,
        t0: float,
        arm: Side | None = None,
        speed_hand_height_m: float | None = None,
        aim_error_deg: float = 0.0,
        elevation_deg: float = 0.0,
        raise_s: float = 0.9,
        hold_s: float = 1.8,
        lower_s: float = 0.8,
    ) -> RenderedGesture:
        """Renders one pointing gesture at map heading ``heading_deg`` (+ ``aim_error_deg``).

        ``arm=None`` picks the natural arm for the heading. ``speed_hand_height_m`` is equation
        2's H (other hand minus head); heights the arm cannot reach are clamped and the truth
        reports the achieved one.
        """
        actual = heading_deg + aim_error_deg
        motion = PointingMotion(
            heading_deg=actual,
            arm=arm or natural_arm(actual, self.person.placement.facing_deg),
            speed_hand_height_m=speed_hand_height_m,
            elevation_deg=elevation_deg,
            raise_s=raise_s,
            hold_s=hold_s,
            lower_s=lower_s,
        )
        truth = gesture_truth(
            motion,
            self.person,
            t0,
            self.fps,
            self.tolerance_m,
            intended_heading_deg=heading_deg,
            band=self.band,
        )
        frames = self.render(motion, t0)
        return RenderedGesture(frames, truth, self.next_t(t0, motion.duration_s), motion)
