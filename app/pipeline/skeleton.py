"""The skeleton data every part of pointbot shares: joint names, bodies and frames.

Joints are stored as one ``(25, 3)`` float array per body in Kinect v2 camera space (metres,
origin at the sensor, X to the sensor's left, Y up, Z out along the sensor's view), so the
recognizer can work on whole arrays instead of per-joint dictionaries. A joint the source did not
deliver is NaN with tracking state 0.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np


class Joint(IntEnum):
    """Kinect v2 joint indices, in the SDK's (and NTU RGB+D's) order."""

    SpineBase = 0
    SpineMid = 1
    Neck = 2
    Head = 3
    ShoulderLeft = 4
    ElbowLeft = 5
    WristLeft = 6
    HandLeft = 7
    ShoulderRight = 8
    ElbowRight = 9
    WristRight = 10
    HandRight = 11
    HipLeft = 12
    KneeLeft = 13
    AnkleLeft = 14
    FootLeft = 15
    HipRight = 16
    KneeRight = 17
    AnkleRight = 18
    FootRight = 19
    SpineShoulder = 20
    HandTipLeft = 21
    ThumbLeft = 22
    HandTipRight = 23
    ThumbRight = 24


JOINT_NAMES: tuple[str, ...] = tuple(j.name for j in Joint)
JOINT_INDEX: dict[str, int] = {name: i for i, name in enumerate(JOINT_NAMES)}
NUM_JOINTS = len(JOINT_NAMES)

#: Tracking states as the Kinect SDK reports them.
NOT_TRACKED, INFERRED, TRACKED = 0, 1, 2

#: Pairs of joints joined by a bone, for drawing and for bone-length plausibility checks.
BONES: tuple[tuple[Joint, Joint], ...] = (
    (Joint.SpineBase, Joint.SpineMid),
    (Joint.SpineMid, Joint.SpineShoulder),
    (Joint.SpineShoulder, Joint.Neck),
    (Joint.Neck, Joint.Head),
    (Joint.SpineShoulder, Joint.ShoulderLeft),
    (Joint.ShoulderLeft, Joint.ElbowLeft),
    (Joint.ElbowLeft, Joint.WristLeft),
    (Joint.WristLeft, Joint.HandLeft),
    (Joint.HandLeft, Joint.HandTipLeft),
    (Joint.WristLeft, Joint.ThumbLeft),
    (Joint.SpineShoulder, Joint.ShoulderRight),
    (Joint.ShoulderRight, Joint.ElbowRight),
    (Joint.ElbowRight, Joint.WristRight),
    (Joint.WristRight, Joint.HandRight),
    (Joint.HandRight, Joint.HandTipRight),
    (Joint.WristRight, Joint.ThumbRight),
    (Joint.SpineBase, Joint.HipLeft),
    (Joint.HipLeft, Joint.KneeLeft),
    (Joint.KneeLeft, Joint.AnkleLeft),
    (Joint.AnkleLeft, Joint.FootLeft),
    (Joint.SpineBase, Joint.HipRight),
    (Joint.HipRight, Joint.KneeRight),
    (Joint.KneeRight, Joint.AnkleRight),
    (Joint.AnkleRight, Joint.FootRight),
)

#: The joints of each arm, keyed by side, as (shoulder, elbow, wrist, hand).
ARM_JOINTS: dict[str, tuple[Joint, Joint, Joint, Joint]] = {
    "left": (Joint.ShoulderLeft, Joint.ElbowLeft, Joint.WristLeft, Joint.HandLeft),
    "right": (Joint.ShoulderRight, Joint.ElbowRight, Joint.WristRight, Joint.HandRight),
}


@dataclass(frozen=True, slots=True)
class Body:
    """One tracked person in one frame.

    ``joints`` is ``(25, 3)`` float64 in metres (NaN where absent); ``tracking`` is ``(25,)`` int8
    with the Kinect states (0 not tracked, 1 inferred, 2 tracked). Absent joints are always 0.
    """

    id: str
    joints: np.ndarray
    tracking: np.ndarray = field(default_factory=lambda: np.full(NUM_JOINTS, TRACKED, np.int8))

    def joint(self, joint: Joint | str) -> np.ndarray:
        """One joint's position (a view, NaN if absent), by enum member or Kinect v2 name."""
        index = JOINT_INDEX[joint] if isinstance(joint, str) else int(joint)
        return self.joints[index]

    @classmethod
    def from_arrays(
        cls, body_id: str, joints: np.ndarray, tracking: np.ndarray | None = None
    ) -> Body:
        """Builds a body, forcing the invariant that absent (NaN) joints are not tracked."""
        joints = np.asarray(joints, dtype=np.float64).reshape(NUM_JOINTS, 3)
        if tracking is None:
            tracking = np.full(NUM_JOINTS, TRACKED, np.int8)
        else:
            tracking = np.asarray(tracking, dtype=np.int8).reshape(NUM_JOINTS).copy()
        tracking[np.isnan(joints).any(axis=1)] = NOT_TRACKED
        return cls(str(body_id), joints, tracking)


@dataclass(frozen=True, slots=True)
class Frame:
    """Everything a sensor saw at time ``t`` (seconds, increasing within a stream)."""

    t: float
    bodies: tuple[Body, ...] = ()

    def body(self, body_id: str) -> Body | None:
        return next((b for b in self.bodies if b.id == body_id), None)
