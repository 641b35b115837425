"""The fast path of the frame format: well-formed canonical frames without the full validator.

Replays and ingest mostly carry pointbot's own canonical frames (Kinect v2 names, string ids,
every joint a list of three numbers), for which checking each rule joint by joint cost more than
the rest of a replay. These functions check the same rules at once (types by set, shape by
array, both coordinate limits by one reduction) and accept only what the full validator in
:mod:`app.device.frame_format` accepts, building the same arrays. Anything else (another joint
set, a ``null`` joint, an integer id, any error at all) returns ``None``, and the full validator
judges it and words the error: errors never come from here. A property test checks that both
paths agree on arbitrary input.
"""

from __future__ import annotations

import math
from itertools import chain
from typing import TYPE_CHECKING, Any

import numpy as np
import orjson

from app.device.frame_limits import MAX_ABS_COORD_M, MAX_BODIES, MAX_BODY_ID_CHARS, MAX_LINE_BYTES
from app.device.joint_sets import to_kinect_v2_space
from app.pipeline.skeleton import JOINT_INDEX, JOINT_NAMES, NUM_JOINTS, TRACKED, Body, Frame

if TYPE_CHECKING:
    from app.device.frame_format import Header


def fast_line(text: str | bytes, header: Header) -> Frame | None:
    """A well-formed frame line decoded without the full validator, or ``None``."""
    if len(text) > MAX_LINE_BYTES:
        return None
    try:
        obj = orjson.loads(text)
    except orjson.JSONDecodeError:
        return None
    return fast_frame(obj, header)


def fast_frame(obj: Any, header: Header) -> Frame | None:
    """A well-formed frame (``t`` and canonical bodies only), or ``None`` for the full validator."""
    if type(obj) is not dict or not obj.keys() <= _FAST_FRAME_KEYS:
        return None
    t = obj.get("t")
    bodies = obj.get("bodies", _NO_BODIES)
    if type(t) is not float and type(t) is not int:
        return None
    if type(bodies) is not list or len(bodies) > MAX_BODIES:
        return None
    try:
        if not math.isfinite(t):
            return None
    except OverflowError:  # an integer beyond any float: the validator says so
        return None
    parsed = []
    for body_obj in bodies:
        body = fast_body(body_obj, header)
        if body is None:
            return None
        parsed.append(body)
    if len(parsed) > 1 and len({b.id for b in parsed}) != len(parsed):
        return None
    return Frame(float(t), tuple(parsed))


_FAST_FRAME_KEYS = frozenset({"t", "bodies"})
_NO_BODIES: list[Any] = []
_FAST_BODY_KEYS = frozenset({"id", "joints", "tracking"})
_NUMBERS = frozenset({float, int})
_INTS = frozenset({int})
_LISTS = frozenset({list})
_THREE = frozenset({3})
_NO_TRACKING: dict[str, int] = {}
_ALL_JOINTS = list(range(NUM_JOINTS))
_NAMES = list(JOINT_NAMES)


def fast_body(obj: Any, header: Header) -> Body | None:
    """A well-formed Kinect v2 body, the same as the full validator builds, or ``None``."""
    if (
        header.joint_set != "kinect_v2"
        or type(obj) is not dict
        or not obj.keys() <= _FAST_BODY_KEYS
    ):
        return None
    body_id = obj.get("id")
    joints_obj = obj.get("joints")
    tracking_obj = obj.get("tracking", _NO_TRACKING)
    if (
        type(body_id) is not str
        or not 0 < len(body_id) <= MAX_BODY_ID_CHARS
        or type(joints_obj) is not dict
        or type(tracking_obj) is not dict
    ):
        return None
    values = list(joints_obj.values())
    try:
        names = list(joints_obj)
        rows = _ALL_JOINTS if names == _NAMES else [JOINT_INDEX[name] for name in names]
        if not set(map(type, values)) <= _LISTS:
            return None
        if not set(map(type, chain.from_iterable(values))) <= _NUMBERS:
            return None
        if not set(map(len, values)) <= _THREE:
            return None
        # fromiter: half the cost of np.array on a list of lists, the same float conversion.
        flat = np.fromiter(chain.from_iterable(values), np.float64, 3 * len(values))
        coords = flat.reshape(len(values), 3)
    except (KeyError, TypeError, ValueError, OverflowError):
        return None
    if coords.shape != (len(values), 3):
        return None
    if header.units != "m":  # Kinect v2 axes are the target's: only millimetres need scaling
        coords = to_kinect_v2_space(coords, header.joint_set, header.units)
    # One reduction checks both limits: NaN fails every comparison, infinity is over the limit.
    if values and not float(np.abs(coords).max()) <= MAX_ABS_COORD_M:
        return None
    complete = rows == _ALL_JOINTS  # every joint, in the canonical order: no scattering
    if complete:
        joints = coords
        tracking = np.full(NUM_JOINTS, TRACKED, np.int8)
    else:
        joints = np.full((NUM_JOINTS, 3), np.nan)
        joints[rows] = coords
        tracking = np.zeros(NUM_JOINTS, np.int8)
        tracking[rows] = TRACKED
    if tracking_obj:
        states = list(tracking_obj.values())
        try:
            names = list(tracking_obj)
            named = _ALL_JOINTS if names == _NAMES else [JOINT_INDEX[name] for name in names]
        except KeyError:
            return None
        if not set(map(type, states)) <= _INTS or min(states) < 0 or max(states) > 2:
            return None
        if complete and named == _ALL_JOINTS:
            tracking = np.array(states, np.int8)
        else:
            present = tracking[named] != 0  # tracking applies to delivered joints only
            tracking[np.asarray(named)[present]] = np.asarray(states, dtype=np.int8)[present]
    return Body(body_id, joints, tracking)
