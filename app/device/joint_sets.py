"""Joint sets of the supported sensors and their conversion onto pointbot's Kinect v2 skeleton.

pointbot works in Kinect v2 camera space (metres; X to the sensor's left, Y up, Z along the view)
with the 25 Kinect v2 joints. Kinect v1 uses the same space with 20 joints under older names; the
Azure Kinect reports 32 joints in millimetres in its depth camera's axes (X right, Y down, Z
forward, seen from the camera), so X and Y flip sign and the unit changes.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from app.pipeline.skeleton import JOINT_INDEX

JointSetName = Literal["kinect_v2", "kinect_v1", "azure_kinect"]
JOINT_SETS: tuple[JointSetName, ...] = ("kinect_v2", "kinect_v1", "azure_kinect")

#: Kinect SDK 1.x joint names, in SDK order, and the Kinect v2 joint each one is.
KINECT_V1_TO_V2: dict[str, str] = {
    "HipCenter": "SpineBase",
    "Spine": "SpineMid",
    "ShoulderCenter": "SpineShoulder",
    "Head": "Head",
    "ShoulderLeft": "ShoulderLeft",
    "ElbowLeft": "ElbowLeft",
    "WristLeft": "WristLeft",
    "HandLeft": "HandLeft",
    "ShoulderRight": "ShoulderRight",
    "ElbowRight": "ElbowRight",
    "WristRight": "WristRight",
    "HandRight": "HandRight",
    "HipLeft": "HipLeft",
    "KneeLeft": "KneeLeft",
    "AnkleLeft": "AnkleLeft",
    "FootLeft": "FootLeft",
    "HipRight": "HipRight",
    "KneeRight": "KneeRight",
    "AnkleRight": "AnkleRight",
    "FootRight": "FootRight",
}

#: Azure Kinect body-tracking joints (k4abt order) and the Kinect v2 joint each one becomes;
#: ``None`` for joints v2 has no counterpart of (clavicles, face points).
AZURE_KINECT_TO_V2: dict[str, str | None] = {
    "PELVIS": "SpineBase",
    "SPINE_NAVEL": "SpineMid",
    "SPINE_CHEST": "SpineShoulder",
    "NECK": "Neck",
    "CLAVICLE_LEFT": None,
    "SHOULDER_LEFT": "ShoulderLeft",
    "ELBOW_LEFT": "ElbowLeft",
    "WRIST_LEFT": "WristLeft",
    "HAND_LEFT": "HandLeft",
    "HANDTIP_LEFT": "HandTipLeft",
    "THUMB_LEFT": "ThumbLeft",
    "CLAVICLE_RIGHT": None,
    "SHOULDER_RIGHT": "ShoulderRight",
    "ELBOW_RIGHT": "ElbowRight",
    "WRIST_RIGHT": "WristRight",
    "HAND_RIGHT": "HandRight",
    "HANDTIP_RIGHT": "HandTipRight",
    "THUMB_RIGHT": "ThumbRight",
    "HIP_LEFT": "HipLeft",
    "KNEE_LEFT": "KneeLeft",
    "ANKLE_LEFT": "AnkleLeft",
    "FOOT_LEFT": "FootLeft",
    "HIP_RIGHT": "HipRight",
    "KNEE_RIGHT": "KneeRight",
    "ANKLE_RIGHT": "AnkleRight",
    "FOOT_RIGHT": "FootRight",
    "HEAD": "Head",
    "NOSE": None,
    "EYE_LEFT": None,
    "EAR_LEFT": None,
    "EYE_RIGHT": None,
    "EAR_RIGHT": None,
}
AZURE_KINECT_JOINTS: tuple[str, ...] = tuple(AZURE_KINECT_TO_V2)

#: For each joint set: source name -> index in the Kinect v2 skeleton (absent: dropped joint).
_TARGET_INDEX: dict[str, dict[str, int | None]] = {
    "kinect_v2": dict(JOINT_INDEX),
    "kinect_v1": {src: JOINT_INDEX[dst] for src, dst in KINECT_V1_TO_V2.items()},
    "azure_kinect": {
        src: (JOINT_INDEX[dst] if dst is not None else None)
        for src, dst in AZURE_KINECT_TO_V2.items()
    },
}

#: The unit each joint set's native data comes in.
NATIVE_UNITS: dict[str, Literal["m", "mm"]] = {
    "kinect_v2": "m",
    "kinect_v1": "m",
    "azure_kinect": "mm",
}

#: Per-axis sign that turns a joint set's axes into Kinect v2 camera axes.
_AXIS_SIGN: dict[str, np.ndarray] = {
    "kinect_v2": np.array([1.0, 1.0, 1.0]),
    "kinect_v1": np.array([1.0, 1.0, 1.0]),
    "azure_kinect": np.array([-1.0, -1.0, 1.0]),
}


def target_index(joint_set: str) -> dict[str, int | None]:
    """Maps a joint set's names onto Kinect v2 indices (``None``: known but not carried over)."""
    try:
        return _TARGET_INDEX[joint_set]
    except KeyError:
        raise ValueError(
            f"unknown joint_set {joint_set!r}; expected one of {', '.join(JOINT_SETS)}"
        ) from None


def to_kinect_v2_space(points: np.ndarray, joint_set: str, units: str) -> np.ndarray:
    """Converts ``(..., 3)`` points of a joint set in ``units`` into Kinect v2 camera metres."""
    scale = {"m": 1.0, "mm": 0.001}.get(units)
    if scale is None:
        raise ValueError(f"unknown units {units!r}; expected 'm' or 'mm'")
    return np.asarray(points, dtype=np.float64) * (_AXIS_SIGN[joint_set] * scale)


def azure_confidence_to_tracking(confidence: int) -> int:
    """Azure Kinect confidence (0 none, 1 low, 2 medium, 3 high) as a Kinect tracking state."""
    return 0 if confidence <= 0 else (1 if confidence == 1 else 2)
