"""MediaPipe Pose's 33 landmarks mapped onto pointbot's 25 Kinect v2 joints.

MediaPipe names the person's own left and right (as the Kinect does), so ``left_shoulder``
becomes ``ShoulderLeft`` whatever the camera sees. Twelve Kinect joints have a landmark of their
own; the other thirteen are built from neighbouring landmarks and are *approximations*
(:data:`APPROXIMATED_JOINTS`): MediaPipe has no spine, neck or head centre, and its hand points
are knuckles, not the palm centre and fingertip the Kinect reports. The pointing ray
(shoulder→hand) uses one direct joint and one approximated one whose error lies along the
forearm, so the direction is hardly affected.

Visibility (MediaPipe's 0..1 likelihood that a landmark is in view and not occluded) becomes the
Kinect tracking state: at least ``tracked_visibility`` tracked, at least ``inferred_visibility``
inferred (MediaPipe still guesses the position, as the Kinect SDK does for an occluded joint),
below that not tracked. A joint built from several landmarks takes the weakest state among them.

Positions come in MediaPipe's camera-aligned axes (x right in the image, y down, z away from the
camera, metres); :func:`camera_to_kinect` turns them into Kinect v2 camera space (X to the
sensor's left, Y up, Z along the view): X and Y change sign.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.pipeline.skeleton import INFERRED, NOT_TRACKED, NUM_JOINTS, TRACKED, Body, Joint

#: MediaPipe Pose landmark names, in the model's order (33).
POSE_LANDMARKS: tuple[str, ...] = (
    "nose",
    "left_eye_inner",
    "left_eye",
    "left_eye_outer",
    "right_eye_inner",
    "right_eye",
    "right_eye_outer",
    "left_ear",
    "right_ear",
    "mouth_left",
    "mouth_right",
    "left_shoulder",
    "right_shoulder",
    "left_elbow",
    "right_elbow",
    "left_wrist",
    "right_wrist",
    "left_pinky",
    "right_pinky",
    "left_index",
    "right_index",
    "left_thumb",
    "right_thumb",
    "left_hip",
    "right_hip",
    "left_knee",
    "right_knee",
    "left_ankle",
    "right_ankle",
    "left_heel",
    "right_heel",
    "left_foot_index",
    "right_foot_index",
)
NUM_LANDMARKS = len(POSE_LANDMARKS)
LANDMARK_INDEX: dict[str, int] = {name: i for i, name in enumerate(POSE_LANDMARKS)}

#: Kinect v2 joints that are one MediaPipe landmark each.
DIRECT_JOINTS: dict[Joint, str] = {
    Joint.ShoulderLeft: "left_shoulder",
    Joint.ShoulderRight: "right_shoulder",
    Joint.ElbowLeft: "left_elbow",
    Joint.ElbowRight: "right_elbow",
    Joint.WristLeft: "left_wrist",
    Joint.WristRight: "right_wrist",
    Joint.HipLeft: "left_hip",
    Joint.HipRight: "right_hip",
    Joint.KneeLeft: "left_knee",
    Joint.KneeRight: "right_knee",
    Joint.AnkleLeft: "left_ankle",
    Joint.AnkleRight: "right_ankle",
}

#: Kinect v2 joints built from landmarks, with how (documented in docs/device.md).
APPROXIMATED_JOINTS: dict[Joint, str] = {
    Joint.Head: "midpoint of the ears (the head's centre)",
    Joint.SpineShoulder: "midpoint of the shoulders",
    Joint.Neck: "36 % of the way from the shoulders' midpoint to the head",
    Joint.SpineBase: "midpoint of the hips",
    Joint.SpineMid: "48 % of the way from the hips' midpoint to the shoulders' midpoint",
    Joint.HandLeft: "mean of wrist, index and pinky knuckles (the palm's centre)",
    Joint.HandRight: "mean of wrist, index and pinky knuckles (the palm's centre)",
    Joint.HandTipLeft: "index knuckle extended by half the wrist→knuckle length",
    Joint.HandTipRight: "index knuckle extended by half the wrist→knuckle length",
    Joint.ThumbLeft: "the thumb landmark (a knuckle, not the tip)",
    Joint.ThumbRight: "the thumb landmark (a knuckle, not the tip)",
    Joint.FootLeft: "the foot-index landmark (the toes, where the Kinect's is the instep)",
    Joint.FootRight: "the foot-index landmark (the toes, where the Kinect's is the instep)",
}

# Proportions of the spine and neck measured on pointbot's Kinect v2 body model.
_NECK_SHARE = 0.36
_SPINE_MID_SHARE = 0.48
_HAND_TIP_EXTENSION = 0.5


@dataclass(frozen=True, slots=True)
class VisibilityThresholds:
    """Where visibility turns into tracked and inferred (the source's options)."""

    tracked: float = 0.5
    inferred: float = 0.1

    def __post_init__(self) -> None:
        if not 0.0 <= self.inferred <= self.tracked <= 1.0:
            raise ValueError(
                "visibility thresholds need 0 <= inferred <= tracked <= 1, got "
                f"inferred={self.inferred}, tracked={self.tracked}"
            )


def tracking_states(visibility: np.ndarray, thresholds: VisibilityThresholds) -> np.ndarray:
    """``(33,)`` visibility -> ``(33,)`` Kinect tracking states."""
    visibility = np.asarray(visibility, dtype=np.float64)
    states = np.full(visibility.shape, NOT_TRACKED, np.int8)
    states[visibility >= thresholds.inferred] = INFERRED
    states[visibility >= thresholds.tracked] = TRACKED
    return states


def landmarks_to_joints(points: np.ndarray, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(33, 3)`` landmark positions and states -> ``(25, 3)`` joints and ``(25,)`` states.

    Axes and units are kept: call :func:`camera_to_kinect` on the result (or on the input).
    """
    points = np.asarray(points, dtype=np.float64)
    states = np.asarray(states, dtype=np.int8)
    if points.shape != (NUM_LANDMARKS, 3) or states.shape != (NUM_LANDMARKS,):
        raise ValueError(
            f"MediaPipe Pose has {NUM_LANDMARKS} landmarks; got positions {points.shape} and "
            f"states {states.shape}"
        )
    joints = np.full((NUM_JOINTS, 3), np.nan)
    tracking = np.zeros(NUM_JOINTS, np.int8)

    def at(name: str) -> np.ndarray:
        return points[LANDMARK_INDEX[name]]

    def state(*names: str) -> int:
        return int(min(states[LANDMARK_INDEX[n]] for n in names))

    def put(joint: Joint, position: np.ndarray, *names: str) -> None:
        joints[joint] = position
        tracking[joint] = state(*names)

    for joint, name in DIRECT_JOINTS.items():
        put(joint, at(name), name)

    ears = ("left_ear", "right_ear")
    shoulders = ("left_shoulder", "right_shoulder")
    hips = ("left_hip", "right_hip")
    head = (at(ears[0]) + at(ears[1])) / 2
    spine_shoulder = (at(shoulders[0]) + at(shoulders[1])) / 2
    spine_base = (at(hips[0]) + at(hips[1])) / 2
    put(Joint.Head, head, *ears)
    put(Joint.SpineShoulder, spine_shoulder, *shoulders)
    put(Joint.Neck, spine_shoulder + _NECK_SHARE * (head - spine_shoulder), *shoulders, *ears)
    put(Joint.SpineBase, spine_base, *hips)
    put(
        Joint.SpineMid,
        spine_base + _SPINE_MID_SHARE * (spine_shoulder - spine_base),
        *hips,
        *shoulders,
    )
    for side, hand, tip, thumb, foot in (
        ("left", Joint.HandLeft, Joint.HandTipLeft, Joint.ThumbLeft, Joint.FootLeft),
        ("right", Joint.HandRight, Joint.HandTipRight, Joint.ThumbRight, Joint.FootRight),
    ):
        wrist, index, pinky = f"{side}_wrist", f"{side}_index", f"{side}_pinky"
        put(hand, (at(wrist) + at(index) + at(pinky)) / 3, wrist, index, pinky)
        put(tip, at(index) + _HAND_TIP_EXTENSION * (at(index) - at(wrist)), wrist, index)
        put(thumb, at(f"{side}_thumb"), f"{side}_thumb")
        put(foot, at(f"{side}_foot_index"), f"{side}_foot_index")
    joints[tracking == NOT_TRACKED] = np.nan
    return joints, tracking


def camera_to_kinect(points: np.ndarray) -> np.ndarray:
    """Camera axes (x right, y down, z forward; MediaPipe, OpenCV, RealSense) -> Kinect v2."""
    out = np.array(points, dtype=np.float64, copy=True)
    out[..., 0] *= -1.0
    out[..., 1] *= -1.0
    return out


def pose_body(
    body_id: str,
    camera_points: np.ndarray,
    visibility: np.ndarray,
    thresholds: VisibilityThresholds | None = None,
    forced_states: np.ndarray | None = None,
) -> Body:
    """A Kinect v2 :class:`Body` from 33 landmarks in camera axes (metres).

    ``forced_states`` (``(33,)``, optional) caps each landmark's state, e.g. inferred where a
    depth camera had no depth for it.
    """
    states = tracking_states(visibility, thresholds or VisibilityThresholds())
    if forced_states is not None:
        states = np.minimum(states, np.asarray(forced_states, np.int8))
    joints, tracking = landmarks_to_joints(camera_points, states)
    return Body.from_arrays(body_id, camera_to_kinect(joints), tracking)
