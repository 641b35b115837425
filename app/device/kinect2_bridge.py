"""Conversion for the Kinect v2 Windows bridge (``examples/kinect2_bridge.py``).

The Kinect v2 SDK only runs on Windows; the bridge script reads bodies there with ``pykinect2``
and streams them to a pointbot server's ingest endpoint. The conversion lives here, free of
``pykinect2``, so it is tested on every platform: pykinect2's joints are already Kinect v2 camera
space metres in pointbot's joint order (``JointType_SpineBase`` = 0 .. ``JointType_ThumbRight`` =
24), so the work is building the frame object and leaving out untracked joints.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any, Protocol

from app.pipeline.skeleton import JOINT_NAMES, NUM_JOINTS

#: ``pykinect2.PyKinectV2.TrackingState_*``: NotTracked, Inferred, Tracked (same as pointbot's).
KINECT2_TRACKING_STATES = (0, 1, 2)


class _Position(Protocol):
    x: float
    y: float
    z: float


class Kinect2Joint(Protocol):
    """What a ``pykinect2`` ``_Joint`` offers (``body.joints[i]``)."""

    Position: _Position
    TrackingState: int


class Kinect2Body(Protocol):
    """What a ``pykinect2`` ``KinectBody`` offers (``body_frame.bodies[i]``)."""

    is_tracked: bool
    tracking_id: int
    joints: Sequence[Kinect2Joint]


def body_obj(
    tracking_id: int | str,
    positions: Sequence[Sequence[float]],
    states: Sequence[int],
) -> dict[str, Any]:
    """One body in pointbot's frame format from 25 Kinect v2 positions and tracking states."""
    if len(positions) != NUM_JOINTS or len(states) != NUM_JOINTS:
        raise ValueError(
            f"a Kinect v2 body has {NUM_JOINTS} joints; got {len(positions)} positions and "
            f"{len(states)} states"
        )
    joints: dict[str, list[float]] = {}
    tracking: dict[str, int] = {}
    for name, position, state in zip(JOINT_NAMES, positions, states, strict=True):
        state = int(state)
        if state not in KINECT2_TRACKING_STATES:
            raise ValueError(f"joint {name}: tracking state must be 0, 1 or 2, got {state}")
        xyz = [float(v) for v in position]
        if state == 0 or not all(math.isfinite(v) for v in xyz):
            continue  # the SDK's untracked joints carry meaningless coordinates
        joints[name] = xyz
        tracking[name] = state
    return {"id": str(tracking_id), "joints": joints, "tracking": tracking}


def kinect2_body_obj(body: Kinect2Body) -> dict[str, Any]:
    """A ``pykinect2`` body as a frame-format body object."""
    joints = body.joints
    positions = [(joints[i].Position.x, joints[i].Position.y, joints[i].Position.z)
                 for i in range(NUM_JOINTS)]  # fmt: skip
    states = [int(joints[i].TrackingState) for i in range(NUM_JOINTS)]
    return body_obj(body.tracking_id, positions, states)


def kinect2_frame_obj(t: float, bodies: Iterable[Kinect2Body]) -> dict[str, Any]:
    """A frame object (for ``POST /api/frames`` or ``WS /ws/frames``) of the tracked bodies."""
    return {"t": float(t), "bodies": [kinect2_body_obj(b) for b in bodies if b.is_tracked]}
