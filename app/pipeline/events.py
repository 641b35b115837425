"""Every event pointbot emits, as a frozen dataclass with one ``to_json()``.

The recognizer emits the pointing and operator events, the simulated robot its notices, the
runtime config and pause changes. Each class names its wire ``type``; ``to_json()`` is the JSON
the REST API, the WebSockets and ``pointbot detect`` carry, field for field::

    {"type": "pointing_started", "t": 3.2, "body_id": "1", "arm": "right",
     "direction": [0.0, -1.0], "heading_deg": 0.0, "compass": "N", "speed": 2.5,
     "detection_s": 1.0}

Optional fields that are ``None`` (``elevation_deg``, ``ray``, ``sim_t``) are left out of the
JSON, so a consumer sees only what the producer knows. ``event["heading_deg"]`` reads a field by
its wire name, for code written against the JSON. :func:`event_json_schema` is the published
JSON Schema (``GET /api/schema/events``, docs/events.md).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Annotated, Any, ClassVar, Literal

Side = Literal["left", "right"]
EndReason = Literal[
    "hand_lowered",
    "arm_bent",
    "tracking_lost",
    "implausible_body",
    "body_lost",
    "end_of_stream",
    "source_stalled",
]
Vector3 = tuple[float, float, float]


@dataclass(frozen=True, slots=True, kw_only=True)
class WireModel:
    """The shared JSON behaviour: ``to_json()``, and reading a field by its wire name."""

    _omit_none: ClassVar[frozenset[str]] = frozenset()

    def to_json(self) -> dict[str, Any]:
        """The wire JSON: tuples as lists, nested rays as objects, unset optionals left out."""
        out: dict[str, Any] = {}
        for item in dataclasses.fields(self):
            value = getattr(self, item.name)
            if value is None and item.name in self._omit_none:
                continue
            out[item.name] = _jsonable(value)
        return out

    def __getitem__(self, key: str) -> Any:
        if key not in _field_names(type(self)):
            raise KeyError(key)
        return _jsonable(getattr(self, key))

    def get(self, key: str, default: Any = None) -> Any:
        try:
            return self[key]
        except KeyError:
            return default


@dataclass(frozen=True, slots=True, kw_only=True)
class Ray(WireModel):
    """A pointing ray in camera metres: from ``origin`` along the unit ``direction``."""

    origin: Vector3
    direction: Vector3


@dataclass(frozen=True, slots=True, kw_only=True)
class PointingGesture(WireModel):
    """A live gesture as views show it (a body's, or the operator's with ``body_id``)."""

    _omit_none: ClassVar[frozenset[str]] = frozenset({"body_id", "elevation_deg", "ray"})

    body_id: str | None = None
    arm: Side
    direction: tuple[float, float]
    """Unit vector on the floor, camera (x, z)."""
    heading_deg: float
    """Clockwise from the camera's forward direction (north on the map)."""
    compass: str
    speed: float
    """The commanded speed (map px/s), from the speed hand's height."""
    detection_s: float | None = None
    elevation_deg: float | None = None
    """The arm's angle above the floor plane, when the recognizer measures it."""
    ray: Ray | None = None


@dataclass(frozen=True, slots=True, kw_only=True)
class PointingEvent(WireModel):
    """Common fields of the three pointing events (a gesture of the operator)."""

    _omit_none: ClassVar[frozenset[str]] = frozenset(
        {"elevation_deg", "ray", "sensor_id", "map_heading_deg", "map_direction", "map_ray",
         "map_floor_hit"}
    )  # fmt: skip

    type: str
    t: float
    body_id: str
    arm: Side
    direction: tuple[float, float]
    heading_deg: float
    compass: str
    speed: float
    detection_s: float
    """How long the pose was held before the gesture was recognised (s)."""
    elevation_deg: float | None = None
    ray: Ray | None = None
    sensor_id: str | None = None
    """The sensor (``sensor.id``) whose view this is; a hub's own id for fused views."""
    map_heading_deg: float | None = None
    """The ray's heading on the map floor, clockwise from north (app.pipeline.map_frame)."""
    map_direction: tuple[float, float] | None = None
    """Unit (east, north) floor direction of the ray in the map frame."""
    map_ray: Ray | None = None
    """The ray in the map frame (metres; x east, y north, z up from the floor)."""
    map_floor_hit: Vector3 | None = None
    """Where the ray meets the floor (z = 0); absent when it does not within 50 m."""


@dataclass(frozen=True, slots=True, kw_only=True)
class PointingStarted(PointingEvent):
    """The operator started pointing: the robot turns to ``heading_deg`` at ``speed``."""

    type: Literal["pointing_started"] = "pointing_started"


@dataclass(frozen=True, slots=True, kw_only=True)
class PointingUpdated(PointingEvent):
    """The held gesture moved meaningfully (heading or speed)."""

    type: Literal["pointing_updated"] = "pointing_updated"


@dataclass(frozen=True, slots=True, kw_only=True)
class PointingEnded(PointingEvent):
    """The gesture ended; ``reason`` says why, ``duration_s`` how long it was held."""

    type: Literal["pointing_ended"] = "pointing_ended"
    reason: EndReason | str = "hand_lowered"
    duration_s: float = 0.0


@dataclass(frozen=True, slots=True, kw_only=True)
class OperatorChanged(WireModel):
    """Who steers changed; ``body_id`` None: nobody (the operator left)."""

    _omit_none: ClassVar[frozenset[str]] = frozenset({"sensor_id"})

    type: Literal["operator_changed"] = "operator_changed"
    t: float
    body_id: str | None
    previous: str | None
    sensor_id: str | None = None


@dataclass(frozen=True, slots=True, kw_only=True)
class TrackingLost(WireModel):
    """The operator is out of view for longer than the tracking grace."""

    _omit_none: ClassVar[frozenset[str]] = frozenset({"sensor_id"})

    type: Literal["tracking_lost"] = "tracking_lost"
    t: float
    body_id: str
    reason: str = "body_lost"
    sensor_id: str | None = None


@dataclass(frozen=True, slots=True, kw_only=True)
class SensorStalled(WireModel):
    """A hub stopped hearing from a sensor for ``hub.sensor_timeout_s``: its bodies left the
    fused view (the dead-man rule: a gesture only it saw ends, the robot stops)."""

    _omit_none: ClassVar[frozenset[str]] = frozenset({"silent_s"})

    type: Literal["sensor_stalled"] = "sensor_stalled"
    t: float | None
    sensor_id: str
    silent_s: float | None = None


@dataclass(frozen=True, slots=True, kw_only=True)
class SensorResumed(WireModel):
    """A stalled sensor's frames arrive at the hub again."""

    type: Literal["sensor_resumed"] = "sensor_resumed"
    t: float | None
    sensor_id: str


@dataclass(frozen=True, slots=True, kw_only=True)
class RobotNotice(WireModel):
    """Common fields of the simulated robot's notices: ``t`` is the frame's, ``sim_t`` the
    simulation's clock (absent when the simulation itself reports)."""

    _omit_none: ClassVar[frozenset[str]] = frozenset({"sim_t"})

    type: str
    t: float | None
    sim_t: float | None = None


@dataclass(frozen=True, slots=True, kw_only=True)
class WallHit(RobotNotice):
    """The robot touched a wall and stopped; ``center`` and ``point`` in map px."""

    type: Literal["wall_hit"] = "wall_hit"
    center: tuple[float, float] = (0.0, 0.0)
    point: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class GoalReached(RobotNotice):
    type: Literal["goal_reached"] = "goal_reached"


@dataclass(frozen=True, slots=True, kw_only=True)
class Waiting(RobotNotice):
    """The feedback controller stopped at a junction and waits for a gesture."""

    type: Literal["waiting"] = "waiting"


@dataclass(frozen=True, slots=True, kw_only=True)
class RobotReset(RobotNotice):
    type: Literal["robot_reset"] = "robot_reset"


@dataclass(frozen=True, slots=True, kw_only=True)
class RobotPaused(RobotNotice):
    type: Literal["robot_paused"] = "robot_paused"


@dataclass(frozen=True, slots=True, kw_only=True)
class RobotResumed(RobotNotice):
    type: Literal["robot_resumed"] = "robot_resumed"


@dataclass(frozen=True, slots=True, kw_only=True)
class ConfigChanged(WireModel):
    """The config changed; ``patch`` is what was asked for, ``origin`` who asked (api, gui)."""

    type: Literal["config_changed"] = "config_changed"
    t: float | None
    origin: str
    patch: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True, slots=True, kw_only=True)
class RecordingFailed(WireModel):
    """A recording ended because a write failed (a full disk); the file keeps ``frames``."""

    type: Literal["recording_failed"] = "recording_failed"
    t: float | None
    path: str | None = None
    frames: int = 0
    message: str = ""


RecognizerEvent = PointingStarted | PointingUpdated | PointingEnded | OperatorChanged | TrackingLost
"""What :meth:`~app.pipeline.recognizer.Recognizer.process` returns."""

Event = (
    RecognizerEvent
    | WallHit
    | GoalReached
    | Waiting
    | RobotReset
    | RobotPaused
    | RobotResumed
    | ConfigChanged
    | SensorStalled
    | SensorResumed
    | RecordingFailed
)
"""Every event on the server's bus."""

EVENT_CLASSES: tuple[type[WireModel], ...] = (
    PointingStarted,
    PointingUpdated,
    PointingEnded,
    OperatorChanged,
    TrackingLost,
    WallHit,
    GoalReached,
    Waiting,
    RobotReset,
    RobotPaused,
    RobotResumed,
    ConfigChanged,
    SensorStalled,
    SensorResumed,
    RecordingFailed,
)

EVENT_TYPES: tuple[str, ...] = tuple(
    c.__dataclass_fields__["type"].default  # type: ignore[attr-defined]
    for c in EVENT_CLASSES
)


def event_json_schema() -> dict[str, Any]:
    """The JSON Schema of one event as the API sends it (a union tagged by ``type``).

    Events on the bus also carry ``id`` (increasing by one) and ``wall_time`` (Unix seconds).
    """
    from pydantic import Field, TypeAdapter

    adapter: TypeAdapter[Any] = TypeAdapter(Annotated[Event, Field(discriminator="type")])
    schema = adapter.json_schema(mode="serialization")
    for cls in EVENT_CLASSES:  # what to_json() always sends, defaults included
        definition = schema["$defs"][cls.__name__]
        definition["required"] = [
            f.name for f in dataclasses.fields(cls) if f.name not in cls._omit_none
        ]
    schema["title"] = "pointbot event"
    schema["description"] = (
        "One event as GET /api/events and /ws/events send it (plus 'id' and 'wall_time'), "
        "and as pointbot detect writes it (plus 'source'). Optional fields that are unknown "
        "are left out."
    )
    return schema


def _jsonable(value: Any) -> Any:
    if isinstance(value, (tuple, list)):
        return [_jsonable(v) for v in value]
    if isinstance(value, WireModel):
        return value.to_json()
    return value


_FIELDS: dict[type, frozenset[str]] = {}


def _field_names(cls: type) -> frozenset[str]:
    names = _FIELDS.get(cls)
    if names is None:
        names = _FIELDS[cls] = frozenset(f.name for f in dataclasses.fields(cls))
    return names


__all__ = [
    "EVENT_CLASSES",
    "EVENT_TYPES",
    "ConfigChanged",
    "EndReason",
    "Event",
    "GoalReached",
    "OperatorChanged",
    "PointingEnded",
    "PointingEvent",
    "PointingGesture",
    "PointingStarted",
    "PointingUpdated",
    "Ray",
    "RecognizerEvent",
    "RecordingFailed",
    "RobotNotice",
    "RobotPaused",
    "RobotReset",
    "RobotResumed",
    "SensorResumed",
    "SensorStalled",
    "Side",
    "TrackingLost",
    "Waiting",
    "WallHit",
    "WireModel",
    "event_json_schema",
]
