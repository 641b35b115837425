"""Synthetic humans for pointbot: a demo and a test bench without a sensor.

- :mod:`.body_model`: body sizes (:data:`BODY_PRESETS`), placement, forward kinematics;
- :mod:`.motions`: pointing, idle sway, walking and the everyday actions that are *not* pointing;
- :mod:`.person`: a person rendered over a script of motions;
- :mod:`.sensor_model`: Kinect v2 jitter, bias, inferred/untracked joints, drops, time jitter;
- :mod:`.operator`: :class:`VirtualOperator`, gestures as frames plus ground truth;
- :mod:`.scenarios`: scripted multi-person scenes; :mod:`.live`: the interactive source.
"""

from app.device.synthetic.body_model import BODY_PRESETS, BodyShape, Placement, Pose
from app.device.synthetic.live import LiveSyntheticSource
from app.device.synthetic.motions import (
    ACTION_KINDS,
    EverydayAction,
    Idle,
    PointingMotion,
    Sway,
    Walk,
    minimum_jerk,
)
from app.device.synthetic.operator import (
    GestureTruth,
    RenderedGesture,
    VirtualOperator,
    gesture_truth,
    natural_arm,
)
from app.device.synthetic.person import Actor, Segment, SyntheticPerson
from app.device.synthetic.scenarios import SCENARIOS, Scenario, ScenarioSource, make_scenario
from app.device.synthetic.sensor_model import SensorModel, SensorNoise

__all__ = [
    "ACTION_KINDS",
    "BODY_PRESETS",
    "SCENARIOS",
    "Actor",
    "BodyShape",
    "EverydayAction",
    "GestureTruth",
    "Idle",
    "LiveSyntheticSource",
    "Placement",
    "PointingMotion",
    "Pose",
    "RenderedGesture",
    "Scenario",
    "ScenarioSource",
    "Segment",
    "SensorModel",
    "SensorNoise",
    "Sway",
    "SyntheticPerson",
    "VirtualOperator",
    "Walk",
    "gesture_truth",
    "make_scenario",
    "minimum_jerk",
    "natural_arm",
]
