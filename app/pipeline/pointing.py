"""One body's pointing-gesture state machine: idle → holding → pointing → idle.

The paper's criterion (section 3.1) is a hand within ``tolerance_m`` of its shoulder's height,
held for ``hold_s``. Everyday actions meet it too (hands pass shoulder height while reading,
clapping, carrying), so the robust preset adds what makes a pose a *pointing* pose: the arm is
stretched out away from the body, it points steadily during the hold, its joints are really
tracked, the skeleton is a plausible person, and the two arms are not stretched out in parallel
(pushing, pulling). Each check is a config switch, so the ``paper`` preset is this same machine
with the checks off.

Joints arrive as Python lists (one ``[x, y, z]`` per joint) because per-joint arithmetic on
3-vectors is several times faster in plain floats than in numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from app.config import DetectionConfig, PointbotConfig
from app.pipeline.arm import ARM as _ARM
from app.pipeline.arm import (
    ARM_PICKERS,
    ArmReading,
    Band,
    Rotation,
    Side,
    bands,
    pointing_shape,
    read_arm_with,
)
from app.pipeline.arm import HEAD as _HEAD
from app.pipeline.arrival import ArmHistory, rise_extension
from app.pipeline.geometry import (
    angle_between_deg,
    heading_deg,
    heading_difference_deg,
    speed_from_height,
    spread_from_mean_deg,
)
from app.pipeline.gesture import Gesture, Transition
from app.pipeline.hold import ArmHold
from app.pipeline.skeleton import NOT_TRACKED

SIDES: tuple[Side, Side] = ("left", "right")
OTHER_SIDE: dict[Side, Side] = {"left": "right", "right": "left"}
Phase = Literal["idle", "holding", "pointing"]

#: Timestamps are floats; a hold of exactly ``hold_s`` must count even after rounding.
_TIME_EPSILON_S = 1e-6
#: The gesture's first direction is the mean over this last part of the hold (s).
_LATE_WINDOW_S = 0.3
#: A live gesture ends as "arm_bent" only when the extension falls this far below the minimum.
_EXTENSION_HYSTERESIS = 0.1


@dataclass(slots=True)
class PointingDetector:
    """Per-body detector; ``update`` is called once per frame with that body's joints."""

    phase: Phase = "idle"
    gesture: Gesture | None = None
    holds: dict[Side, ArmHold] = field(default_factory=lambda: {s: ArmHold() for s in SIDES})
    readings: dict[Side, ArmReading] = field(default_factory=dict)
    histories: dict[Side, ArmHistory] = field(
        default_factory=lambda: {s: ArmHistory() for s in SIDES}
    )
    _missing_since: float | None = None
    _implausible_since: float | None = None
    _last_dy: float | None = None
    _last_t: float = 0.0
    _to_sensor: Rotation = None
    _ended_t: float | None = None
    """When this body's last gesture ended (the last frame the gesture saw)."""
    _read: bool = False
    """Whether :meth:`read` measured the arms of the frame :meth:`update` is about to take."""
    _in_band: dict[Side, bool] = field(default_factory=dict)
    """Per arm, whether this frame's reading is in the band that starts a gesture."""
    _in_keep_band: bool = False
    """Whether a live gesture's arm is in the (wider) band that keeps the gesture going."""
    _holds_clear: bool = True
    """Whether both holds were cleared and nothing was held since (idle bodies skip it)."""
    startable: tuple[Side, ...] = ()
    """The arms that could start a gesture in the frame just read (in the band, shaped like
    pointing, no gesture live): the hands whose contact with another body matters."""

    def hold_progress(self, t: float, hold_s: float) -> float:
        """How far (0..1) the most advanced hold is; 1 while pointing."""
        if self.phase == "pointing":
            return 1.0
        started = [h.hold_since for h in self.holds.values() if h.hold_since is not None]
        if not started or hold_s <= 0.0:
            return 0.0
        return min(1.0, (t - min(started)) / hold_s)

    def read(
        self,
        t: float,
        rows: list[list[float]],
        tracking: list[int],
        det: DetectionConfig,
        frame_bands: tuple[Band, Band] | None = None,
    ) -> bool:
        """Measures both arms for this frame (and keeps their history for the rise cue).

        The recognizer reads every body first, so that its cross-body checks (contacts) can
        look at the readings before :meth:`update` advances the state machine. Whether each
        arm is in the band is judged here once, for both, and whether a live gesture's arm is
        still in the band that keeps it. ``frame_bands`` is ``bands(det)``, from a caller that
        reads every body of a frame with the same config.

        Returns whether :meth:`update` has anything left to do in this frame. A body with no
        live gesture and both arms out of the band (most bodies, most of the time) is settled
        here: nothing is held, it is idle, and its update may be skipped.
        """
        pick_left, pick_right = ARM_PICKERS[det.ray_method]
        left = read_arm_with(rows, tracking, "left", pick_left)
        right = read_arm_with(rows, tracking, "right", pick_right)
        self.readings = {"left": left, "right": right}
        # Both arms against the band (NaN, an arm not seen, lies in no band).
        start_band, keep_band = frame_bands if frame_bands is not None else bands(det)
        by_height, low, high = start_band
        left_at = abs(left.dy) if by_height else left.elevation_deg
        right_at = abs(right.dy) if by_height else right.elevation_deg
        left_in, right_in = low <= left_at <= high, low <= right_at <= high
        self._in_band = {"left": left_in, "right": right_in}
        startable: tuple[Side, ...] = ()
        gesture = self.gesture
        if gesture is None:
            if left_in and pointing_shape(left, det):
                startable = ("left",)
            if right_in and pointing_shape(right, det):
                startable = ("left", "right") if startable else ("right",)
        else:
            arm = left if gesture.arm == "left" else right
            by_height, low, high = keep_band
            self._in_keep_band = low <= (abs(arm.dy) if by_height else arm.elevation_deg) <= high
        self.startable = startable
        if left.present:
            self.histories["left"].add(t, left.elevation_deg, left.extension)
        if right.present:
            self.histories["right"].add(t, right.elevation_deg, right.extension)
        if gesture is None and not (left_in or right_in):  # arms down: nothing held
            if not self._holds_clear:
                self.holds["left"].clear()
                self.holds["right"].clear()
                self._holds_clear = True
            self.phase = "idle"
            self._read = False
            return False
        self._read = True
        return True

    def update(
        self,
        t: float,
        rows: list[list[float]],
        tracking: list[int],
        implausible: str | None,
        config: PointbotConfig,
        touching: frozenset[Side] = frozenset(),
        to_sensor: Rotation = None,
    ) -> Transition | None:
        """Advances one frame. ``touching`` names the hands that touch another body.

        ``rows`` are levelled joints when leveling is on; ``to_sensor`` rotates levelled
        vectors back into sensor space (for the events' 3D ray). The arms are read here unless
        :meth:`read` already read this frame.
        """
        if not self._read and not self.read(t, rows, tracking, config.detection):
            return None  # settled by read
        self._read = False
        self._to_sensor = to_sensor
        if self.gesture is not None:
            speed = self._speed_for(self.gesture.arm, rows, tracking, config, self.gesture.speed)
            return self._continue(t, speed, implausible, config)
        arm = self._hold(t, implausible, touching, config)
        if arm is None:
            return None
        return self._start(t, arm, self._speed_for(arm.side, rows, tracking, config, None), config)

    def end(self, reason: str) -> Transition | None:
        """Ends a live gesture from outside (the body was lost)."""
        if self.gesture is None:
            return None
        gesture, self.gesture, self.phase = self.gesture, None, "idle"
        for hold in self.holds.values():
            hold.clear()
        self._holds_clear = True
        self._ended_t = self._last_t
        return Transition("ended", gesture, reason)

    @staticmethod
    def _speed_for(
        arm: Side,
        rows: list[list[float]],
        tracking: list[int],
        config: PointbotConfig,
        fallback: float | None,
    ) -> float:
        """Equation 2 from the non-pointing hand's height over the head.

        When that hand or the head is not seen, the gesture keeps its last speed; a gesture that
        starts without it gets the speed of a hand at head height (the middle of the range).
        """
        other_hand = _ARM[OTHER_SIDE[arm]][3]
        h = rows[other_hand][1] - rows[_HEAD][1]
        if tracking[other_hand] == NOT_TRACKED or tracking[_HEAD] == NOT_TRACKED or math.isnan(h):
            return fallback if fallback is not None else speed_from_height(0.0, config.speed)
        return speed_from_height(h, config.speed)

    def _hold(
        self, t: float, implausible: str | None, touching: frozenset[Side], config: PointbotConfig
    ) -> ArmReading | None:
        """Advances both arms' holds; returns the arm that completed (further-reaching if both).

        An arm is in the band (:meth:`read` settles the frames where none is)."""
        self._holds_clear = False
        det = config.detection
        symmetric: bool | None = None  # judged once, when an arm in the band first asks
        completed: list[ArmReading] = []
        for side in SIDES:
            reading, hold = self.readings[side], self.holds[side]
            if not self._in_band[side]:
                hold.clear()
                continue
            if hold.band_since is None:
                hold.band_since = t
            # Shaped like pointing (judged in read) and the body a person (robust checks).
            if side not in self.startable or (
                config.body.check_plausibility and implausible is not None
            ):
                hold.hold_since = hold.vetoed_since = None
                continue
            direction = reading.direction
            assert direction is not None
            if hold.hold_since is None:
                hold.start(t, direction)
            else:
                hold.sum_x += direction[0]
                hold.sum_z += direction[1]
                if (
                    det.check_spread
                    and spread_from_mean_deg(hold.sum_x, hold.sum_z, direction) > det.max_spread_deg
                ):
                    hold.start(t, direction)
            # Both arms out in parallel (pushing) or a hand touching someone (a handshake) vetoes
            # the start; a brief veto, such as the other hand passing through a pushing-like pose
            # on its way up, only holds it back, a lasting one restarts the hold.
            if symmetric is None:
                symmetric = det.reject_symmetric and self._symmetric(config)
            if symmetric or (det.reject_contact and side in touching):
                if hold.vetoed_since is None:
                    hold.vetoed_since = t
                if t - hold.vetoed_since > det.veto_grace_s + _TIME_EPSILON_S:
                    vetoed_since = hold.vetoed_since
                    hold.start(t, direction)  # the hold counts from the end of the veto
                    hold.vetoed_since = vetoed_since
                continue
            hold.vetoed_since = None
            hold.frames += 1
            hold.tracked_frames += reading.tracked
            since = hold.hold_since
            assert since is not None  # started above
            held_s = t - since
            if held_s >= det.hold_s - _LATE_WINDOW_S:
                hold.late_x += direction[0]
                hold.late_z += direction[1]
            if held_s < det.hold_s - _TIME_EPSILON_S:
                continue
            # Kinect flags joints inferred for a few frames now and then, which must neither break
            # nor delay the hold; an arm it only guessed at for most of the hold is not a gesture.
            tracked_share = hold.tracked_frames / hold.frames
            if det.require_tracked_arm and tracked_share < det.min_tracked_share:
                continue
            if det.require_rise and not self._rose(side, hold, reading, det):
                continue
            completed.append(reading)
        if not completed:
            holds = self.holds
            holding = holds["left"].hold_since is not None or holds["right"].hold_since is not None
            self.phase = "holding" if holding else "idle"
            return None
        return max(completed, key=lambda r: r.reach)

    def _start(
        self, t: float, reading: ArmReading, speed: float, config: PointbotConfig
    ) -> Transition:
        direction = reading.direction
        assert direction is not None
        hold = self.holds[reading.side]
        assert hold.band_since is not None
        # The held direction averaged over the hold's last moments: sensor jitter on the hand is
        # a few millimetres per frame, several degrees on a short arm pointing at the sensor;
        # a longer average would lag real people, whose arms drift by 10° or more while held.
        norm = math.hypot(hold.late_x, hold.late_z)
        if norm > 0.0:
            direction = (hold.late_x / norm, hold.late_z / norm)
        heading = heading_deg(direction, config.sensor.yaw_deg)
        gesture = Gesture(
            arm=reading.side,
            started_t=t,
            detection_s=t - hold.band_since,
            direction=direction,
            heading_deg=heading,
            speed=speed,
            emitted_heading_deg=heading,
            emitted_speed=speed,
        )
        gesture.aim(reading, self._to_sensor)
        self.gesture, self.phase = gesture, "pointing"
        self._missing_since = self._implausible_since = None
        self._last_dy, self._last_t = reading.dy, t
        return Transition("started", gesture)

    def _continue(
        self, t: float, speed: float, implausible: str | None, config: PointbotConfig
    ) -> Transition | None:
        gesture = self.gesture
        assert gesture is not None
        det = config.detection
        reading = self.readings[gesture.arm]
        if not reading.present or reading.direction is None:
            if self._missing_since is None:
                self._missing_since = t
            if t - self._missing_since > det.tracking_grace_s + _TIME_EPSILON_S:
                return self.end("tracking_lost")
            return None
        self._missing_since = None
        if implausible is not None and config.body.check_plausibility:
            if self._implausible_since is None:
                self._implausible_since = t
            if t - self._implausible_since > det.tracking_grace_s + _TIME_EPSILON_S:
                return self.end("implausible_body")
        else:
            self._implausible_since = None
        if not self._in_keep_band:  # judged by read
            return self.end("hand_lowered")
        if det.require_extension and reading.extension < det.min_extension - _EXTENSION_HYSTERESIS:
            return self.end("arm_bent")
        previous_dy, previous_t = self._last_dy, self._last_t
        self._last_dy, self._last_t = reading.dy, t
        if not self._in_band[gesture.arm]:  # judged by read, in the band that starts gestures
            # Inside the hysteresis margin the hand is on its way out: hold the last values.
            return None
        moving = (
            previous_dy is not None
            and t > previous_t
            and abs(reading.dy - previous_dy) / (t - previous_t) > det.settle_speed_mps
        )
        if moving:
            # The arm is being raised or lowered: its direction is not what the user means, and
            # the speed hand usually drops with it.
            return None
        gesture.direction = reading.direction
        gesture.heading_deg = heading_deg(reading.direction, config.sensor.yaw_deg)
        gesture.speed = speed
        gesture.aim(reading, self._to_sensor)
        moved = heading_difference_deg(gesture.heading_deg, gesture.emitted_heading_deg)
        if (
            moved >= det.update_heading_deg
            or abs(speed - gesture.emitted_speed) >= det.update_speed
        ):
            gesture.emitted_heading_deg, gesture.emitted_speed = gesture.heading_deg, speed
            return Transition("updated", gesture)
        return None

    def _symmetric(self, config: PointbotConfig) -> bool:
        """Both arms stretched out at shoulder height in parallel: pushing or pulling."""
        det = config.detection
        left, right = self.readings["left"], self.readings["right"]
        # Pushing keeps both hands at shoulder height: the paper's band, whatever the criterion
        # (a speed hand raised in front is not half of a push).
        highest = det.tolerance_m + det.release_hysteresis_m
        for r in (left, right):
            if (
                not r.present
                or abs(r.dy) > highest
                or r.extension < det.min_extension
                or r.reach < det.min_reach_m
            ):
                return False
        # The floor directions last: while one arm points, the other usually hangs, and a
        # hanging arm fails above without one.
        left_direction, right_direction = left.arm_direction, right.arm_direction
        if left_direction is None or right_direction is None:
            return False
        return angle_between_deg(left_direction, right_direction) < det.symmetric_angle_deg

    def _rose(self, side: Side, hold: ArmHold, reading: ArmReading, det: DetectionConfig) -> bool:
        """Judged once per hold: did the arm swing up straight into its pose?"""
        if hold.rose is None:
            assert hold.hold_since is not None
            if self._ended_t is not None and hold.hold_since - self._ended_t <= det.rise_window_s:
                # Re-aiming right after a gesture (or switching arms, the speed hand becoming the
                # pointing hand) needs no fresh rise from below.
                hold.rose = True
                return True
            straightness = rise_extension(
                self.histories[side],
                hold.hold_since,
                det.rise_window_s,
                reading.elevation_deg,
                det.rise_deg,
            )
            hold.rose = straightness is not None and straightness >= det.rise_min_extension
        return hold.rose
