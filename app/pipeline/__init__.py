"""The recognizer: pure functions and small state machines, no I/O and no wall clock.

Everything here is deterministic given the frames, so recordings replay to the same events::

    from app.pipeline import Recognizer, PointingStarted
    recognizer = Recognizer()                    # the robust preset; Recognizer(config) to tune
    for frame in frames:                         # app.pipeline.Frame, e.g. from app.device
        for event in recognizer.process(frame):
            if isinstance(event, PointingStarted):
                print(event.heading_deg, event.speed)

- :mod:`.skeleton`: :class:`Frame`, :class:`Body`, :class:`Joint` (Kinect v2's 25 joints);
- :mod:`.recognizer`: :class:`Recognizer`, its :class:`RecognizerState` and :class:`BodyView`;
- :mod:`.events`: every event as a frozen dataclass with ``to_json()``, and their JSON Schema;
- :mod:`.pointing`, :mod:`.geometry`, :mod:`.plausibility`, :mod:`.one_euro`: the parts.
"""

from app.pipeline.events import (
    EVENT_CLASSES,
    ConfigChanged,
    Event,
    GoalReached,
    OperatorChanged,
    PointingEnded,
    PointingEvent,
    PointingGesture,
    PointingStarted,
    PointingUpdated,
    Ray,
    RecognizerEvent,
    RobotNotice,
    RobotPaused,
    RobotReset,
    RobotResumed,
    TrackingLost,
    Waiting,
    WallHit,
    event_json_schema,
)
from app.pipeline.recognizer import EVENT_TYPES, BodyView, Recognizer, RecognizerState
from app.pipeline.skeleton import INFERRED, JOINT_NAMES, NOT_TRACKED, TRACKED, Body, Frame, Joint

__all__ = [
    "EVENT_CLASSES",
    "EVENT_TYPES",
    "INFERRED",
    "JOINT_NAMES",
    "NOT_TRACKED",
    "TRACKED",
    "Body",
    "BodyView",
    "ConfigChanged",
    "Event",
    "Frame",
    "GoalReached",
    "Joint",
    "OperatorChanged",
    "PointingEnded",
    "PointingEvent",
    "PointingGesture",
    "PointingStarted",
    "PointingUpdated",
    "Ray",
    "Recognizer",
    "RecognizerEvent",
    "RecognizerState",
    "RobotNotice",
    "RobotPaused",
    "RobotReset",
    "RobotResumed",
    "TrackingLost",
    "Waiting",
    "WallHit",
    "event_json_schema",
]
