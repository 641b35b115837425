"""The recognizer: skeleton frames in, per-body state and gesture events out.

It owns one track per body id (a One Euro filter, a plausibility verdict and a
:class:`~app.pipeline.pointing.PointingDetector`) and the choice of the operator: the first
plausible body that completes a pointing gesture steers, and keeps steering until it has been out
of view for ``operator.lost_timeout_s``. Other bodies are tracked and shown but their gestures
emit nothing, so a passer-by cannot take the robot over.

Events are the frozen dataclasses of :mod:`app.pipeline.events` (``PointingStarted``,
``PointingUpdated``, ``PointingEnded``, ``OperatorChanged``, ``TrackingLost``); ``to_json()`` gives
the wire form::

    {"type": "pointing_started", "t": 3.2, "body_id": "1", "arm": "right",
     "direction": [0.0, -1.0], "elevation_deg": 17.0,
     "ray": {"origin": [0.2, 0.4, 2.0], "direction": [0.0, 0.29, -0.96]},
     "heading_deg": 0.0, "compass": "N", "speed": 2.5, "detection_s": 1.0}

with ``type`` one of :data:`EVENT_TYPES`; ``pointing_ended`` adds ``reason`` and ``duration_s``,
``operator_changed`` has ``previous``, ``tracking_lost`` has ``reason``. ``direction``,
``heading_deg`` and ``elevation_deg`` are measured after leveling (against the world's vertical,
see :mod:`app.pipeline.leveling`); ``ray`` is the 3D pointing ray in sensor space.

The recognizer is pure: no clock, no I/O; time is the frames' ``t``. Replaying the same frames
gives the same events.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from app.config import PointbotConfig
from app.pipeline.arm import may_point
from app.pipeline.contacts import hands_touching
from app.pipeline.events import (
    OperatorChanged,
    PointingEnded,
    PointingGesture,
    PointingStarted,
    PointingUpdated,
    Ray,
    RecognizerEvent,
    TrackingLost,
)
from app.pipeline.leveling import Leveler, TiltEstimator, spine_of
from app.pipeline.map_frame import SensorPose, map_fields
from app.pipeline.one_euro import OneEuroFilter, filter_together
from app.pipeline.plausibility import count_tracked, implausibilities, implausibility
from app.pipeline.pointing import Gesture, PointingDetector, Side, Transition
from app.pipeline.skeleton import Body, Frame, Joint

Event = RecognizerEvent
_HAND_SHOULDER: tuple[tuple[Side, int, int], ...] = (
    ("left", int(Joint.HandLeft), int(Joint.ShoulderLeft)),
    ("right", int(Joint.HandRight), int(Joint.ShoulderRight)),
)
EVENT_TYPES: tuple[str, ...] = (
    "pointing_started",
    "pointing_updated",
    "pointing_ended",
    "operator_changed",
    "tracking_lost",
)
"""The ``type`` of every event the recognizer emits."""


@dataclass(slots=True)
class BodyTrack:
    """What the recognizer remembers of one body id between frames."""

    id: str
    first_seen_t: float
    last_seen_t: float
    detector: PointingDetector = field(default_factory=PointingDetector)
    filter: OneEuroFilter | None = None
    joints: np.ndarray | None = None
    """The joints the detector saw last (filtered when the filter is on)."""
    tracking: np.ndarray | None = None
    rows: list[list[float]] = field(default_factory=list)
    """``joints`` as Python lists, for the detector's scalar arithmetic."""
    states: list[int] = field(default_factory=list)
    rejected: str | None = None
    """Why the skeleton is not a plausible person (``None``: it is)."""
    lost_reported: bool = False


@dataclass(frozen=True, slots=True)
class BodyView:
    """A read-only snapshot of one body for views (the viser scene, ``GET /api/state``)."""

    id: str
    joints: np.ndarray
    tracking: np.ndarray
    rejected: str | None
    is_operator: bool
    phase: str
    hold_progress: float
    shoulder_y: dict[str, float]
    gesture: PointingGesture | None
    stale: bool
    """True when this body was not in the latest frame (kept during the lost timeout)."""


@dataclass(frozen=True, slots=True)
class RecognizerState:
    t: float | None
    operator_id: str | None
    bodies: tuple[BodyView, ...]
    gesture: PointingGesture | None
    """The operator's live gesture (with its ``body_id``), or ``None``."""


class Recognizer:
    """Feeds frames through the per-body detectors and arbitrates who the operator is."""

    def __init__(self, config: PointbotConfig | None = None) -> None:
        self._config = config or PointbotConfig()
        self._tracks: dict[str, BodyTrack] = {}
        self._operator: str | None = None
        self._t: float | None = None
        self._leveler = Leveler()
        self._joints = np.empty((0, 25, 3))
        """This frame's (filtered) joints of every body, stacked in frame order."""

    @property
    def config(self) -> PointbotConfig:
        return self._config

    @config.setter
    def config(self, config: PointbotConfig) -> None:
        """Applies a new config from the next frame on (live tuning keeps tracks and gestures)."""
        self._config = config
        for track in self._tracks.values():
            if track.filter is not None:
                self._tune(track.filter)

    @property
    def operator_id(self) -> str | None:
        return self._operator

    @property
    def tilt(self) -> TiltEstimator:
        """The running estimate of the sensor's tilt (used when ``sensor.level`` is auto)."""
        return self._leveler.tilt

    def sensor_tilt_deg(self) -> tuple[float, float] | None:
        """``(pitch_deg, roll_deg)`` the skeletons are levelled by now; ``None``: not levelled."""
        return self._leveler.angles()

    def reset(self) -> None:
        self._tracks.clear()
        self._operator = None
        self._t = None
        self._leveler.reset()

    def finish(self, t: float | None = None) -> list[Event]:
        """Ends the stream: a gesture still live ends with reason ``end_of_stream``.

        ``t`` defaults to the last frame's time. The tracks stay, so a caller that keeps going
        anyway starts from idle.
        """
        end_t = t if t is not None else self._t
        if end_t is None:
            return []
        events: list[Event] = []
        for track in self._tracks.values():
            ended = track.detector.end("end_of_stream")
            if ended is not None and track.id == self._operator:
                events.append(_pointing_event(ended, track.id, end_t))
        return events

    def process(self, frame: Frame) -> list[Event]:
        """Advances every body by one frame; returns the events it caused, in order."""
        t = frame.t
        self._t = t
        transitions: dict[str, Transition] = {}
        tracks = []
        for body in frame.bodies:
            track = self._tracks.get(body.id)
            if track is None:
                track = self._tracks[body.id] = BodyTrack(body.id, t, t)
            tracks.append(track)
        self._observe(tracks, frame.bodies, t)
        self._level_tracks(t, tracks)
        contacts = self._contacts(tracks)
        for track in tracks:
            transition = self._detect(track, t, contacts.get(track.id, frozenset()))
            if transition is not None:
                transitions[track.id] = transition

        events: list[Event] = []
        seen = {body.id for body in frame.bodies}
        self._expire(t, seen, events)
        self._bound_tracks(t, seen, events)
        if self._operator is not None:
            transition = transitions.get(self._operator)
            if transition is not None:
                events.append(_pointing_event(transition, self._operator, t))
        else:
            self._elect(t, frame, events)
        if events:
            events = self._with_map_fields(events)
        return events

    def _with_map_fields(self, events: list[Event]) -> list[Event]:
        """``sensor_id`` and the map-frame ray, heading and floor hit (app.pipeline.map_frame)."""
        config = self._config
        sensor = config.sensor
        # The map pose takes the tilt the skeletons are levelled by (the running estimate when
        # sensor.level is auto), so a tilted sensor whose config says level still maps right.
        pitch_deg, roll_deg = self._leveler.angles() or (sensor.pitch_deg, sensor.roll_deg)
        pose = SensorPose.from_angles(
            sensor.id, sensor.position_m, sensor.yaw_deg, pitch_deg, roll_deg
        )
        out: list[Event] = []
        for event in events:
            track = self._tracks.get(str(event.get("body_id")))
            joints = track.joints if track is not None else None
            fields = map_fields(event, pose, joints, config.detection.ray_method)
            out.append(dataclasses.replace(event, **fields))
        return out

    def state(self) -> RecognizerState:
        """A snapshot for views; computed on demand, so it costs nothing when nobody looks."""
        config = self._config
        views = []
        for track in self._tracks.values():
            if track.joints is None or track.tracking is None:
                continue
            detector = track.detector
            views.append(
                BodyView(
                    id=track.id,
                    joints=track.joints,
                    tracking=track.tracking,
                    rejected=track.rejected,
                    is_operator=track.id == self._operator,
                    phase=detector.phase,
                    hold_progress=detector.hold_progress(
                        track.last_seen_t, config.detection.hold_s
                    ),
                    shoulder_y={s: r.shoulder_y for s, r in detector.readings.items()},
                    gesture=(
                        _gesture_view(detector.gesture) if detector.gesture is not None else None
                    ),
                    stale=track.last_seen_t != self._t,
                )
            )
        operator = self._tracks.get(self._operator) if self._operator else None
        gesture = operator.detector.gesture if operator is not None else None
        return RecognizerState(
            t=self._t,
            operator_id=self._operator,
            bodies=tuple(views),
            gesture=(_gesture_view(gesture, self._operator) if gesture is not None else None),
        )

    def _observe(self, tracks: list[BodyTrack], bodies: tuple[Body, ...], t: float) -> None:
        """Filters the bodies' joints (all together) and judges whether each is a person."""
        config = self._config
        if config.filter.enabled:
            for track in tracks:
                if track.filter is None:
                    track.filter = OneEuroFilter()
                    self._tune(track.filter)
            filters = [track.filter for track in tracks if track.filter is not None]
            filtered = filter_together(filters, t, [body.joints for body in bodies])
        else:
            for track in tracks:
                track.filter = None
            filtered = np.array([body.joints for body in bodies])
        self._joints = filtered
        # Levelled by the rotation in force (the tilt estimate moves slowly); _level_tracks
        # redoes it in the rare frame where the rotation changes. Plausibility is rotation-free.
        level = self._leveler.rotation
        levelled = filtered @ level.T if level is not None and bodies else filtered
        joints_rows = levelled.tolist()  # (B, 25, 3) as lists in one call, for the detectors
        states_rows: list[list[int]] | None = None
        if not config.body.check_plausibility:
            verdicts: list[str | None] = [None] * len(tracks)
        elif len(tracks) > 1:  # one array pass for the crowd
            tracking = np.array([body.tracking for body in bodies])
            verdicts = implausibilities(levelled, tracking, joints_rows, config.body)
            states_rows = tracking.tolist()
        else:
            states_rows = [body.tracking.tolist() for body in bodies]
            verdicts = [
                implausibility(rows, count_tracked(states), config.body)
                for rows, states in zip(joints_rows, states_rows, strict=True)
            ]
        if states_rows is None:
            states_rows = [body.tracking.tolist() for body in bodies]
        for track, body, joints, rows, states, verdict in zip(
            tracks, bodies, filtered, joints_rows, states_rows, verdicts, strict=True
        ):
            track.last_seen_t = t
            track.lost_reported = False
            track.joints, track.tracking = joints, body.tracking
            track.rows, track.states = rows, states
            track.rejected = verdict

    def _level_tracks(self, t: float, tracks: list[BodyTrack]) -> None:
        """Turns this frame's joints into the world's vertical frame (``sensor.level``)."""
        leveler = self._leveler
        spines = []
        if self._config.sensor.level == "auto":
            spines = [
                spine
                for tr in tracks
                if tr.rejected is None
                and tr.joints is not None
                and (spine := spine_of(tr.joints, tr.states)) is not None
            ]
        used = leveler.rotation
        level = leveler.update(t, self._config.sensor, spines)
        if level is used:
            return
        for tr in tracks:
            if tr.joints is not None:
                tr.rows = (
                    (tr.joints @ level.T).tolist() if level is not None else tr.joints.tolist()
                )

    def _detect(self, track: BodyTrack, t: float, touching: frozenset[Side]) -> Transition | None:
        return track.detector.update(
            t,
            track.rows,
            track.states,
            track.rejected,
            self._config,
            touching,
            self._leveler.to_sensor,
        )

    def _contacts(self, tracks: list[BodyTrack]) -> dict[str, frozenset[Side]]:
        """Which hands of each body touch another plausible body (handshakes, handing over)."""
        det = self._config.detection
        if len(tracks) < 2 or not det.reject_contact:
            return {}
        people = [tr for tr in tracks if tr.rejected is None and tr.joints is not None]
        if len(people) < 2:
            return {}
        # Only a hand near shoulder height can start a gesture; most frames have none.
        candidates: list[tuple[int, Side, int]] = [
            (i, side, hand)
            for i, tr in enumerate(people)
            for side, hand, shoulder in _HAND_SHOULDER
            if may_point(tr.rows[hand], tr.rows[shoulder], det)
        ]
        if not candidates:
            return {}
        # Everyone plausible (the usual case): the frame's joints are already stacked.
        everyone = len(people) == len(tracks)
        hits = hands_touching(
            self._joints if everyone else [tr.joints for tr in people if tr.joints is not None],
            [i for i, _, _ in candidates],
            [hand for _, _, hand in candidates],
            det.contact_distance_m,
        )
        contacts: dict[str, set[Side]] = {}
        for (i, side, _), hit in zip(candidates, hits, strict=True):
            if hit:
                contacts.setdefault(people[i].id, set()).add(side)
        return {body_id: frozenset(sides) for body_id, sides in contacts.items()}

    def _tune(self, one_euro: OneEuroFilter) -> None:
        f = self._config.filter
        one_euro.min_cutoff_hz, one_euro.beta, one_euro.d_cutoff_hz = (
            f.min_cutoff_hz,
            f.beta,
            f.d_cutoff_hz,
        )

    def _expire(self, t: float, seen: set[str], events: list[Event]) -> None:
        """Ends gestures of bodies gone from view and drops bodies gone for the lost timeout."""
        grace = self._config.detection.tracking_grace_s
        timeout = self._config.operator.lost_timeout_s
        for track in list(self._tracks.values()):
            if track.id in seen:
                continue
            unseen = t - track.last_seen_t
            is_operator = track.id == self._operator
            if unseen > grace and not track.lost_reported:
                track.lost_reported = True
                ended = track.detector.end("body_lost")
                if is_operator:
                    if ended is not None:
                        events.append(_pointing_event(ended, track.id, t))
                    events.append(TrackingLost(t=t, body_id=track.id, reason="body_lost"))
            if unseen > max(timeout, grace):
                del self._tracks[track.id]
                if is_operator:
                    self._operator = None
                    events.append(OperatorChanged(t=t, body_id=None, previous=track.id))

    def source_stalled(self, reason: str = "source_stalled") -> list[Event]:
        """The dead-man rule: the source went silent, so no gesture may outlive it.

        Called by the live loop (which owns the wall clock) when no frame came for
        ``source.stall_timeout_s``. The operator's gesture ends and tracking is lost, both with
        ``reason``; every track is dropped, so the next frame starts afresh (a new hold is
        needed before anyone steers again). Idempotent: a second call emits nothing.
        """
        t = self._t if self._t is not None else 0.0
        events: list[Event] = []
        operator = self._tracks.get(self._operator) if self._operator else None
        if operator is not None:
            ended = operator.detector.end(reason)
            if ended is not None:
                events.append(_pointing_event(ended, operator.id, t))
            if not operator.lost_reported:
                events.append(TrackingLost(t=t, body_id=operator.id, reason=reason))
        if self._operator is not None:
            events.append(OperatorChanged(t=t, body_id=None, previous=self._operator))
        self._tracks.clear()
        self._operator = None
        return events

    @property
    def track_count(self) -> int:
        return len(self._tracks)

    def _bound_tracks(self, t: float, seen: set[str], events: list[Event]) -> None:
        """Keeps at most ``source.max_tracks`` tracks: a stream of ever-new body ids (a broken
        producer) must not grow memory. The longest unseen go first, the operator last."""
        limit = self._config.source.max_tracks
        excess = len(self._tracks) - limit
        if excess <= 0:
            return
        order = sorted(
            self._tracks.values(),
            key=lambda tr: (tr.id == self._operator, tr.id in seen, tr.last_seen_t),
        )
        for track in order[:excess]:
            del self._tracks[track.id]
            if track.id == self._operator:
                self._operator = None
                events.append(OperatorChanged(t=t, body_id=None, previous=track.id))

    def _elect(self, t: float, frame: Frame, events: list[Event]) -> None:
        """Without an operator, the first body in the frame with a live valid gesture takes over."""
        for body in frame.bodies:
            track = self._tracks.get(body.id)
            if track is None:  # dropped by the track bound
                continue
            gesture = track.detector.gesture
            if gesture is None or track.rejected is not None:
                continue
            previous, self._operator = self._operator, body.id
            events.append(OperatorChanged(t=t, body_id=body.id, previous=previous))
            events.append(_pointing_event(Transition("started", gesture), body.id, t))
            return


def _ray(gesture: Gesture) -> Ray:
    origin, ray = gesture.ray_origin, gesture.ray_direction
    return Ray(
        origin=(float(origin[0]), float(origin[1]), float(origin[2])),
        direction=(float(ray[0]), float(ray[1]), float(ray[2])),
    )


def _gesture_view(gesture: Gesture, body_id: str | None = None) -> PointingGesture:
    return PointingGesture(
        body_id=body_id,
        arm=gesture.arm,
        direction=(gesture.direction[0], gesture.direction[1]),
        heading_deg=gesture.heading_deg,
        compass=gesture.compass,
        speed=gesture.speed,
        detection_s=gesture.detection_s,
        elevation_deg=gesture.elevation_deg,
        ray=_ray(gesture),
    )


def _pointing_event(transition: Transition, body_id: str, t: float) -> Event:
    g = transition.gesture
    direction = (g.direction[0], g.direction[1])
    if transition.kind == "ended":
        return PointingEnded(
            t=t,
            body_id=body_id,
            arm=g.arm,
            direction=direction,
            heading_deg=g.heading_deg,
            compass=g.compass,
            speed=g.speed,
            detection_s=g.detection_s,
            elevation_deg=g.elevation_deg,
            ray=_ray(g),
            reason=transition.reason,
            duration_s=t - g.started_t,
        )
    kind = PointingStarted if transition.kind == "started" else PointingUpdated
    return kind(
        t=t,
        body_id=body_id,
        arm=g.arm,
        direction=direction,
        heading_deg=g.heading_deg,
        compass=g.compass,
        speed=g.speed,
        detection_s=g.detection_s,
        elevation_deg=g.elevation_deg,
        ray=_ray(g),
    )


__all__ = [
    "EVENT_TYPES",
    "BodyView",
    "Event",
    "Recognizer",
    "RecognizerState",
    "Side",
]
