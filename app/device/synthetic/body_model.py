"""A parametric human: body sizes, where the person stands, and forward kinematics to 25 joints.

Synthetic data is only useful if the recognizer cannot tell it apart from a Kinect v2 skeleton, so
the proportions here are those of Kinect v2 skeletons (measured on the NTU RGB+D samples: the
sensor's shoulders sit lower and closer together than anatomical ones, its upper arm is about
0.24 m, its forearm 0.22 m), scaled by the person's height.

Conventions (the recognizer's): Kinect v2 camera space, metres, X to the sensor's left, Y up, Z
along the sensor's view. With the default sensor pose (facing south) north is −Z and east is +X.
A person's *facing* is a map heading in degrees clockwise from north; the default 0 means facing
north, i.e. standing in front of the sensor and looking at it, so the person's right is +X.

A :class:`Pose` says where each hand is relative to its shoulder (camera axes), which is what
gestures are about; :func:`forward_kinematics` fills in elbows by two-bone inverse kinematics and
everything else from the body's proportions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np

from app.pipeline.skeleton import NUM_JOINTS, Joint

Side = Literal["left", "right"]
UP = np.array([0.0, 1.0, 0.0])


@dataclass(frozen=True, slots=True)
class BodyShape:
    """A person's size. Lengths are Kinect-skeleton bone lengths in metres, not anatomical ones."""

    height_m: float = 1.75
    shoulder_width_m: float = 0.30
    hip_width_m: float = 0.14
    upper_arm_m: float = 0.245
    forearm_m: float = 0.225
    #: Wrist to the Kinect ``Hand`` joint (the middle of the palm).
    hand_m: float = 0.07
    #: Hand joint to the finger tips.
    hand_tip_m: float = 0.05
    thumb_m: float = 0.05
    name: str = "custom"

    @classmethod
    def from_height(cls, height_m: float, name: str = "custom", **overrides: float) -> BodyShape:
        """Proportions scaled from a 1.75 m adult; ``overrides`` replace individual lengths."""
        k = height_m / 1.75
        shape = cls(
            height_m=height_m,
            shoulder_width_m=0.30 * k,
            hip_width_m=0.14 * k,
            upper_arm_m=0.245 * k,
            forearm_m=0.225 * k,
            hand_m=0.07 * k,
            hand_tip_m=0.05 * k,
            thumb_m=0.05 * k,
            name=name,
        )
        return replace(shape, **overrides) if overrides else shape

    @property
    def arm_reach_m(self) -> float:
        """Shoulder to the Hand joint with the arm straight (the recognizer's arm length)."""
        return self.upper_arm_m + self.forearm_m + self.hand_m

    # Joint heights above the floor, as fractions of the height (Kinect skeleton landmarks).
    @property
    def head_y(self) -> float:
        return 0.915 * self.height_m

    @property
    def neck_y(self) -> float:
        return 0.845 * self.height_m

    @property
    def spine_shoulder_y(self) -> float:
        return 0.805 * self.height_m

    @property
    def shoulder_y(self) -> float:
        return 0.79 * self.height_m

    @property
    def spine_mid_y(self) -> float:
        return 0.66 * self.height_m

    @property
    def spine_base_y(self) -> float:
        return 0.525 * self.height_m

    @property
    def hip_y(self) -> float:
        return 0.515 * self.height_m

    @property
    def knee_y(self) -> float:
        return 0.285 * self.height_m

    @property
    def ankle_y(self) -> float:
        return 0.045 * self.height_m

    @property
    def foot_y(self) -> float:
        return 0.02 * self.height_m

    @property
    def head_above_shoulder_m(self) -> float:
        """Head minus shoulder height: where a hand at "head height" (speed H = 0) sits."""
        return self.head_y - self.shoulder_y


#: Body sizes for scenarios and tests: a child, a small, a medium and a tall adult, and a broad one.
BODY_PRESETS: dict[str, BodyShape] = {
    "child": BodyShape.from_height(1.30, "child"),
    "small": BodyShape.from_height(1.55, "small"),
    "medium": BodyShape.from_height(1.75, "medium"),
    "tall": BodyShape.from_height(1.92, "tall"),
    "broad": BodyShape.from_height(1.80, "broad", shoulder_width_m=0.38, hip_width_m=0.18),
}


def heading_vector(heading_deg: float) -> np.ndarray:
    """The camera-space unit vector (x, 0, z) of a map heading, clockwise from north (−Z)."""
    h = math.radians(heading_deg)
    return np.array([math.sin(h), 0.0, -math.cos(h)])


@dataclass(frozen=True, slots=True)
class Placement:
    """Where a person stands and which way they face, in camera space."""

    x_m: float = 0.0
    #: Distance in front of the sensor; 2 m keeps a whole adult in a Kinect v2's view.
    z_m: float = 2.0
    #: Map heading the person faces; 0 = north = towards the default sensor.
    facing_deg: float = 0.0
    #: The floor's Y: minus the sensor's height above the floor.
    floor_y_m: float = -0.9

    @property
    def forward(self) -> np.ndarray:
        return heading_vector(self.facing_deg)

    @property
    def right(self) -> np.ndarray:
        return heading_vector(self.facing_deg + 90.0)

    def basis(self) -> np.ndarray:
        """Rows: the body's right, up and forward axes in camera space."""
        return np.stack([self.right, UP, self.forward])

    def to_camera(self, local: np.ndarray) -> np.ndarray:
        """Body-local (right, up, forward) metres above the floor point -> camera space."""
        local = np.asarray(local, dtype=np.float64)
        origin = np.array([self.x_m, self.floor_y_m, self.z_m])
        return origin + local @ self.basis()

    def direction(self, right: float, up: float, forward: float) -> np.ndarray:
        """A body-local direction (not a point) in camera axes."""
        return right * self.right + up * UP + forward * self.forward


@dataclass(frozen=True, slots=True)
class Pose:
    """What a motion asks of the body at one instant.

    Hands are given as offsets from their own shoulder in camera axes, because a pointing heading
    is a direction on the map, whatever way the torso faces. ``None`` lets the arm hang at rest.
    """

    left_hand: np.ndarray | None = None
    right_hand: np.ndarray | None = None
    #: Upper-body displacement (camera axes, m): sway, leaning; the legs stay put.
    torso_shift: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def hand(self, side: Side) -> np.ndarray | None:
        return self.left_hand if side == "left" else self.right_hand


def side_sign(side: Side) -> float:
    """+1 for the right side (the person's right is their local +right axis), −1 for the left."""
    return 1.0 if side == "right" else -1.0


def rest_hand_offset(shape: BodyShape, placement: Placement, side: Side) -> np.ndarray:
    """A hanging arm's hand, relative to its shoulder: down, a little forward and out."""
    direction = placement.direction(0.06 * side_sign(side), -1.0, 0.08)
    return direction / np.linalg.norm(direction) * (0.96 * shape.arm_reach_m)


def shoulder_position(
    shape: BodyShape, placement: Placement, side: Side, torso_shift: np.ndarray | None = None
) -> np.ndarray:
    """A shoulder joint in camera space (before any arm motion)."""
    local = np.array([side_sign(side) * shape.shoulder_width_m / 2, shape.shoulder_y, 0.0])
    point = placement.to_camera(local)
    return point if torso_shift is None else point + torso_shift


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _perpendicular(v: np.ndarray, d: np.ndarray) -> np.ndarray | None:
    p = v - np.dot(v, d) * d
    n = float(np.linalg.norm(p))
    return p / n if n > 1e-6 else None


def solve_arm(
    shape: BodyShape, placement: Placement, side: Side, shoulder: np.ndarray, offset: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Two-bone IK: (elbow, wrist, hand) for a hand ``offset`` from the shoulder.

    The hand lands exactly on the requested point (clamped into the arm's reach), so a gesture's
    shoulder→hand direction is exactly what the motion asked for; the elbow bends down, back and
    out, as a relaxed arm does.
    """
    a = shape.upper_arm_m
    b = shape.forearm_m + shape.hand_m
    distance = float(np.linalg.norm(offset))
    if distance < 1e-9:
        offset = placement.direction(0.0, -1.0, 0.0) * (a + b)
        distance = a + b
    d = offset / distance
    distance = min(max(distance, abs(a - b) + 1e-3), (a + b) * (1.0 - 1e-9))
    hand = shoulder + d * distance
    pole = placement.direction(0.4 * side_sign(side), -1.0, -0.6)
    normal = _perpendicular(pole, d)
    if normal is None:
        normal = _perpendicular(placement.direction(side_sign(side), 0.0, 0.0), d)
        assert normal is not None
    cos_alpha = (a * a + distance * distance - b * b) / (2 * a * distance)
    cos_alpha = min(1.0, max(-1.0, cos_alpha))
    sin_alpha = math.sqrt(1.0 - cos_alpha * cos_alpha)
    elbow = shoulder + a * (cos_alpha * d + sin_alpha * normal)
    wrist = elbow + shape.forearm_m * _unit(hand - elbow)
    return elbow, wrist, hand


def forward_kinematics(shape: BodyShape, placement: Placement, pose: Pose) -> np.ndarray:
    """All 25 Kinect v2 joints ``(25, 3)`` in camera space for a body in a pose."""
    j = np.zeros((NUM_JOINTS, 3))
    shift = np.asarray(pose.torso_shift, dtype=np.float64)
    hw = shape.hip_width_m / 2
    h = shape.height_m

    # Torso and legs in one matrix product: rows of (joint, right, up, forward, torso weight).
    spec = (
        (Joint.SpineBase, 0.0, shape.spine_base_y, 0.0, 0.5),
        (Joint.SpineMid, 0.0, shape.spine_mid_y, -0.01 * h, 0.8),
        (Joint.SpineShoulder, 0.0, shape.spine_shoulder_y, 0.0, 1.0),
        (Joint.Neck, 0.0, shape.neck_y, 0.005 * h, 1.0),
        (Joint.Head, 0.0, shape.head_y, 0.012 * h, 1.0),
        (Joint.HipLeft, -hw, shape.hip_y, 0.0, 0.5),
        (Joint.KneeLeft, -hw * 1.05, shape.knee_y, 0.012 * h, 0.0),
        (Joint.AnkleLeft, -hw * 1.1, shape.ankle_y, -0.01 * h, 0.0),
        (Joint.FootLeft, -hw * 1.2, shape.foot_y, 0.045 * h, 0.0),
        (Joint.HipRight, hw, shape.hip_y, 0.0, 0.5),
        (Joint.KneeRight, hw * 1.05, shape.knee_y, 0.012 * h, 0.0),
        (Joint.AnkleRight, hw * 1.1, shape.ankle_y, -0.01 * h, 0.0),
        (Joint.FootRight, hw * 1.2, shape.foot_y, 0.045 * h, 0.0),
    )
    table = np.array([row[1:] for row in spec])
    index = [int(row[0]) for row in spec]
    j[index] = placement.to_camera(table[:, :3]) + table[:, 3:4] * shift

    for side, (sh, el, wr, ha, tip, thumb) in {
        "left": (Joint.ShoulderLeft, Joint.ElbowLeft, Joint.WristLeft, Joint.HandLeft,
                 Joint.HandTipLeft, Joint.ThumbLeft),
        "right": (Joint.ShoulderRight, Joint.ElbowRight, Joint.WristRight, Joint.HandRight,
                  Joint.HandTipRight, Joint.ThumbRight),
    }.items():  # fmt: skip
        shoulder = shoulder_position(shape, placement, side, shift)  # type: ignore[arg-type]
        offset = pose.hand(side)  # type: ignore[arg-type]
        if offset is None:
            offset = rest_hand_offset(shape, placement, side)  # type: ignore[arg-type]
        elbow, wrist, hand = solve_arm(shape, placement, side, shoulder, offset)  # type: ignore[arg-type]
        forearm_dir = _unit(hand - wrist)
        thumb_dir = _perpendicular(UP, forearm_dir)
        if thumb_dir is None:
            thumb_dir = _perpendicular(placement.forward, forearm_dir)
        assert thumb_dir is not None
        j[sh], j[el], j[wr], j[ha] = shoulder, elbow, wrist, hand
        j[tip] = hand + shape.hand_tip_m * forearm_dir
        j[thumb] = wrist + 0.5 * shape.hand_m * forearm_dir + shape.thumb_m * thumb_dir
    return j
