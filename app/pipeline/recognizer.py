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

import numpy as np

from app.config import PointbotConfig
from app.pipeline.arm import ROW_JOINTS, bands
from app.pipeline.events import (
    OperatorChanged,
    RecognizerEvent,
    TrackingLost,
)
from app.pipeline.gesture_events import gesture_view, pointing_event
from app.pipeline.leveling import Leveler, TiltEstimator, spines_of
from app.pipeline.map_frame import SensorPose
from app.pipeline.one_euro import OneEuroFilter, filter_together
from app.pipeline.plausibility import count_tracked, implausibilities, implausibility
from app.pipeline.pointing import Side, Transition
from app.pipeline.skeleton import Body, Frame
from app.pipeline.track import BodyTrack, touching_hands
from app.pipeline.views import BodyView, RecognizerState

Event = RecognizerEvent
EVENT_TYPES: tuple[str, ...] = (
    "pointing_started",
    "pointing_updated",
    "pointing_ended",
    "operator_changed",
    "tracking_lost",
)
"""The ``type`` of every event the recognizer emits."""
_NO_CONTACT: frozenset[Side] = frozenset()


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
        self._pose: tuple[tuple[object, ...], SensorPose] | None = None
        """The map pose events were last given, with the angles it was made for."""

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
                events.append(pointing_event(ended, track.id, end_t, self._map_pose()))
        return events

    def process(self, frame: Frame) -> list[Event]:
        """Advances every body by one frame; returns the events it caused, in order."""
        t = frame.t
        self._t = t
        transitions: dict[str, Transition] = {}
        tracks = []
        filtering = self._config.filter.enabled
        for body in frame.bodies:
            track = self._tracks.get(body.id)
            if track is None:
                track = self._tracks[body.id] = BodyTrack(body.id, t, t)
            if filtering and track.filter is None:
                track.filter = OneEuroFilter()
                self._tune(track.filter)
            tracks.append(track)
        states, rejected = self._observe(tracks, frame.bodies, t)
        self._level_tracks(t, tracks, states, rejected)
        det = self._config.detection
        frame_bands = bands(det)  # to start a gesture, to keep one
        # Bodies with their arms down and no gesture are settled by the reading itself.
        active = [
            track
            for track in tracks
            if track.detector.read(t, track.rows, track.states, det, frame_bands)
        ]
        contacts = self._contacts(tracks)
        config, to_sensor = self._config, self._leveler.to_sensor
        for track in active:
            transition = track.detector.update(
                t,
                track.rows,
                track.states,
                track.rejected,
                config,
                contacts.get(track.id, _NO_CONTACT) if contacts else _NO_CONTACT,
                to_sensor,
            )
            if transition is not None:
                transitions[track.id] = transition

        events: list[Event] = []
        seen = {body.id for body in frame.bodies}
        if len(seen) < len(self._tracks):  # some body is out of view
            self._expire(t, seen, events)
        self._bound_tracks(t, seen, events)
        if self._operator is not None:
            transition = transitions.get(self._operator)
            if transition is not None:
                events.append(pointing_event(transition, self._operator, t, self._map_pose()))
        else:
            self._elect(t, frame, events)
        return events

    def _map_pose(self) -> SensorPose:
        """The sensor's pose in the map, for the events' ``sensor_id`` and map fields.

        Every event is made with them in its one construction (app.pipeline.gesture_events).
        The pose is made again only when the config or the tilt estimate changes it.
        """
        sensor = self._config.sensor
        # The map pose takes the tilt the skeletons are levelled by (the running estimate when
        # sensor.level is auto), so a tilted sensor whose config says level still maps right.
        pitch_deg, roll_deg = self._leveler.angles() or (sensor.pitch_deg, sensor.roll_deg)
        key = (sensor.id, tuple(sensor.position_m), sensor.yaw_deg, pitch_deg, roll_deg)
        if self._pose is None or self._pose[0] != key:
            pose = SensorPose.from_angles(
                sensor.id, sensor.position_m, sensor.yaw_deg, pitch_deg, roll_deg
            )
            self._pose = (key, pose)
        return self._pose[1]

    def state(self) -> RecognizerState:
        """A snapshot for views; computed on demand, so it costs nothing when nobody looks."""
        config = self._config
        views = [
            track.view(track.id == self._operator, self._t, config.detection.hold_s)
            for track in self._tracks.values()
            if track.joints is not None and track.tracking is not None
        ]
        operator = self._tracks.get(self._operator) if self._operator else None
        gesture = operator.detector.gesture if operator is not None else None
        return RecognizerState(
            t=self._t,
            operator_id=self._operator,
            bodies=tuple(views),
            gesture=(gesture_view(gesture, self._operator) if gesture is not None else None),
        )

    def _observe(
        self, tracks: list[BodyTrack], bodies: tuple[Body, ...], t: float
    ) -> tuple[list[list[int]], list[str | None]]:
        """Filters the bodies' joints (all together) and judges whether each is a person.

        Returns each body's tracking states and why it is not a plausible person (``None``: it
        is), in frame order, for the leveling that follows.
        """
        config = self._config
        if not bodies:
            self._joints = np.empty((0, 25, 3))
            return [], []
        if config.filter.enabled:  # process gave every track its filter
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
        read = filtered[:, :ROW_JOINTS]
        levelled = read @ level.T if level is not None else read
        joints_rows = levelled.tolist()  # (B, ROW_JOINTS, 3) as lists in one call
        states_rows: list[list[int]] = [body.tracking.tolist() for body in bodies]
        if not config.body.check_plausibility:
            verdicts: list[str | None] = [None] * len(tracks)
        elif len(tracks) > 3:  # one array pass for a crowd (its set-up costs three bodies)
            verdicts = implausibilities(levelled, states_rows, joints_rows, config.body)
        else:
            verdicts = [
                implausibility(rows, count_tracked(states), config.body)
                for rows, states in zip(joints_rows, states_rows, strict=True)
            ]
        for track, body, joints, rows, states, verdict in zip(
            tracks, bodies, filtered, joints_rows, states_rows, verdicts, strict=True
        ):
            track.last_seen_t = t
            track.lost_reported = False
            track.joints, track.tracking = joints, body.tracking
            track.rows, track.states = rows, states
            track.rejected = verdict
        return states_rows, verdicts

    def _level_tracks(
        self,
        t: float,
        tracks: list[BodyTrack],
        states: list[list[int]],
        rejected: list[str | None],
    ) -> None:
        """Turns this frame's joints into the world's vertical frame (``sensor.level``)."""
        leveler = self._leveler
        spines = []
        if self._config.sensor.level == "auto" and tracks:
            spines = spines_of(self._joints, states, rejected)
        used = leveler.rotation
        level = leveler.update(t, self._config.sensor, spines)
        if level is used:
            return
        for tr in tracks:
            if tr.joints is not None:
                read = tr.joints[:ROW_JOINTS]
                tr.rows = (read @ level.T).tolist() if level is not None else read.tolist()

    def _contacts(self, tracks: list[BodyTrack]) -> dict[str, frozenset[Side]]:
        """Which hands of each body touch another plausible body (handshakes, handing over)."""
        det = self._config.detection
        if len(tracks) < 2 or not det.reject_contact:
            return {}
        return touching_hands(tracks, self._joints, det)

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
                        events.append(pointing_event(ended, track.id, t, self._map_pose()))
                    events.append(self._tracking_lost(t, track.id, "body_lost"))
            if unseen > max(timeout, grace):
                del self._tracks[track.id]
                if is_operator:
                    self._operator = None
                    events.append(self._operator_changed(t, None, track.id))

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
                events.append(pointing_event(ended, operator.id, t, self._map_pose()))
            if not operator.lost_reported:
                events.append(self._tracking_lost(t, operator.id, reason))
        if self._operator is not None:
            events.append(self._operator_changed(t, None, self._operator))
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
                events.append(self._operator_changed(t, None, track.id))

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
            events.append(self._operator_changed(t, body.id, previous))
            started = Transition("started", gesture)
            events.append(pointing_event(started, body.id, t, self._map_pose()))
            return

    def _operator_changed(self, t: float, body_id: str | None, previous: str | None) -> Event:
        sensor_id = self._map_pose().sensor_id
        return OperatorChanged(t=t, body_id=body_id, previous=previous, sensor_id=sensor_id)

    def _tracking_lost(self, t: float, body_id: str, reason: str) -> Event:
        sensor_id = self._map_pose().sensor_id
        return TrackingLost(t=t, body_id=body_id, reason=reason, sensor_id=sensor_id)


__all__ = [
    "EVENT_TYPES",
    "BodyView",
    "Event",
    "Recognizer",
    "RecognizerState",
    "Side",
]
