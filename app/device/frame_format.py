"""pointbot's frame format: JSON Lines shared by file replay, network ingest and recordings.

An optional first line is a header::

    {"format": "pointbot-frames", "version": 1, "joint_set": "kinect_v2", "units": "m"}

and every other line is one frame::

    {"t": 12.345, "bodies": [{"id": "1", "joints": {"Head": [x, y, z], ...},
                              "tracking": {"Head": 2, ...}}]}

``t`` is seconds and increases strictly. Joints use the header's joint set (Kinect v2 names by
default) and units; they are converted here into Kinect v2 camera metres so nothing downstream
cares where a frame came from. A joint may be absent or ``null``; ``tracking`` is optional (absent
means tracked). A frame object may carry its own ``joint_set`` and ``units`` keys, for network
producers that send no header.

Every error is a :class:`FrameFormatError` whose message names where (line, body, joint) and what.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from app.device import json_limits
from app.device.frame_fast import fast_body, fast_frame, fast_line
from app.device.frame_limits import (
    MAX_ABS_COORD_M,
    MAX_BODIES,
    MAX_BODY_ID_CHARS,
    MAX_LINE_BYTES,
)
from app.device.joint_sets import (
    JOINT_SETS,
    NATIVE_UNITS,
    azure_confidence_to_tracking,
    target_index,
    to_kinect_v2_space,
)
from app.jsonio import dumps
from app.pipeline.skeleton import JOINT_NAMES, NUM_JOINTS, TRACKED, Body, Frame

FORMAT_NAME = "pointbot-frames"
FORMAT_VERSION = 1


class FrameFormatError(ValueError):
    """A frame or header that breaks the format; ``str(error)`` says where and what."""

    def __init__(self, where: str, problem: str) -> None:
        super().__init__(f"{where}: {problem}" if where else problem)
        self.where = where
        self.problem = problem


@dataclass(frozen=True, slots=True)
class Header:
    """What a stream's first line declares about the frames after it."""

    joint_set: str = "kinect_v2"
    units: str = "m"
    version: int = FORMAT_VERSION

    def to_obj(self) -> dict[str, Any]:
        return {
            "format": FORMAT_NAME,
            "version": self.version,
            "joint_set": self.joint_set,
            "units": self.units,
        }


def is_header(obj: Any) -> bool:
    return isinstance(obj, dict) and "format" in obj and "t" not in obj


def parse_header(obj: Any, where: str = "header") -> Header:
    """Validates a decoded header object."""
    if not isinstance(obj, dict):
        raise FrameFormatError(where, "a header must be a JSON object")
    if obj.get("format") != FORMAT_NAME:
        raise FrameFormatError(where, f"format must be {FORMAT_NAME!r}, got {obj.get('format')!r}")
    version = obj.get("version", FORMAT_VERSION)
    if version != FORMAT_VERSION:
        raise FrameFormatError(
            where, f"unsupported version {version!r} (this reads {FORMAT_VERSION})"
        )
    joint_set = obj.get("joint_set", "kinect_v2")
    if joint_set not in JOINT_SETS:
        raise FrameFormatError(
            where, f"joint_set must be one of {', '.join(JOINT_SETS)}, got {joint_set!r}"
        )
    units = obj.get("units", NATIVE_UNITS[joint_set])
    if units not in ("m", "mm"):
        raise FrameFormatError(where, f"units must be 'm' or 'mm', got {units!r}")
    unknown = set(obj) - {"format", "version", "joint_set", "units", "meta"}
    if unknown:
        raise FrameFormatError(where, f"unknown header keys: {', '.join(sorted(unknown))}")
    return Header(joint_set=joint_set, units=units, version=version)


def decode_json(text: str | bytes, where: str, max_bytes: int | None = MAX_LINE_BYTES) -> Any:
    """Decodes one JSON document, with the size and nesting limits and a located error."""
    if max_bytes is not None and len(text) > max_bytes:
        raise FrameFormatError(where, f"line is {len(text)} bytes, over the {max_bytes} limit")
    try:
        return json_limits.loads(text)
    except json_limits.JsonLimitError as error:
        raise FrameFormatError(where, str(error)) from None


def parse_frame_line(
    text: str | bytes, line_no: int | None = None, header: Header = Header()
) -> Frame:
    """Parses one frame line; ``line_no`` (1-based) goes into error messages."""
    where = f"line {line_no}" if line_no is not None else "frame"
    return frame_from_obj(decode_json(text, where), where, header)


def frame_from_obj(obj: Any, where: str = "frame", header: Header = Header()) -> Frame:
    """Validates a decoded frame object and converts it into a :class:`Frame`."""
    fast = fast_frame(obj, header)
    if fast is not None:
        return fast
    if not isinstance(obj, dict):
        raise FrameFormatError(where, f"a frame must be a JSON object, got {type(obj).__name__}")
    unknown = set(obj) - {"t", "bodies", "joint_set", "units"}
    if unknown:
        raise FrameFormatError(where, f"unknown frame keys: {', '.join(sorted(unknown))}")
    if "joint_set" in obj or "units" in obj:
        header = parse_header(
            {
                "format": FORMAT_NAME,
                "joint_set": obj.get("joint_set", header.joint_set),
                **({"units": obj["units"]} if "units" in obj else {}),
            },
            where,
        )
    t = obj.get("t")
    if isinstance(t, bool) or not isinstance(t, int | float):
        raise FrameFormatError(where, f"'t' must be a number of seconds, got {t!r}")
    if not math.isfinite(t):
        raise FrameFormatError(where, f"'t' must be finite, got {t!r}")
    bodies = obj.get("bodies", [])
    if not isinstance(bodies, list):
        raise FrameFormatError(where, "'bodies' must be a list")
    if len(bodies) > MAX_BODIES:
        raise FrameFormatError(where, f"{len(bodies)} bodies, over the limit of {MAX_BODIES}")
    parsed = tuple(_body_from_obj(b, f"{where}: bodies[{i}]", header) for i, b in enumerate(bodies))
    ids = [b.id for b in parsed]
    if len(set(ids)) != len(ids):
        raise FrameFormatError(where, f"duplicate body ids in {ids}")
    return Frame(float(t), parsed)


def _body_from_obj(obj: Any, where: str, header: Header) -> Body:
    fast = fast_body(obj, header)
    if fast is not None:
        return fast
    return _validated_body(obj, where, header)


def _validated_body(obj: Any, where: str, header: Header) -> Body:
    """The full validator: every rule checked joint by joint, each error located and worded."""
    if not isinstance(obj, dict):
        raise FrameFormatError(where, "a body must be a JSON object")
    unknown = set(obj) - {"id", "joints", "tracking"}
    if unknown:
        raise FrameFormatError(where, f"unknown body keys: {', '.join(sorted(unknown))}")
    body_id = obj.get("id")
    if isinstance(body_id, bool) or not isinstance(body_id, str | int):
        raise FrameFormatError(where, f"'id' must be a string or integer, got {body_id!r}")
    body_id = str(body_id)
    if not body_id or len(body_id) > MAX_BODY_ID_CHARS:
        raise FrameFormatError(where, f"'id' must have 1 to {MAX_BODY_ID_CHARS} characters")
    joints_obj = obj.get("joints")
    if not isinstance(joints_obj, dict):
        raise FrameFormatError(where, "'joints' must be an object of joint name -> [x, y, z]")
    tracking_obj = obj.get("tracking", {})
    if not isinstance(tracking_obj, dict):
        raise FrameFormatError(where, "'tracking' must be an object of joint name -> 0, 1 or 2")

    index_of = target_index(header.joint_set)
    raw = np.full((NUM_JOINTS, 3), np.nan)
    tracking = np.zeros(NUM_JOINTS, np.int8)
    for name, value in joints_obj.items():
        if name not in index_of:
            raise FrameFormatError(
                where, f"unknown joint {name!r} for joint set {header.joint_set}"
            )
        if value is None:
            continue
        if (
            not isinstance(value, list)
            or len(value) != 3
            or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
        ):
            raise FrameFormatError(
                where, f"joint {name!r} must be [x, y, z] numbers, got {value!r}"
            )
        if not all(math.isfinite(v) for v in value):
            raise FrameFormatError(where, f"joint {name!r} has a non-finite coordinate: {value!r}")
        index = index_of[name]
        if index is None:
            continue
        raw[index] = value
        tracking[index] = TRACKED
    for name, state in tracking_obj.items():
        if name not in index_of:
            raise FrameFormatError(where, f"tracking names unknown joint {name!r}")
        limit = 3 if header.joint_set == "azure_kinect" else 2
        if isinstance(state, bool) or not isinstance(state, int) or not 0 <= state <= limit:
            raise FrameFormatError(where, f"tracking of {name!r} must be 0..{limit}, got {state!r}")
        index = index_of[name]
        if index is None or np.isnan(raw[index, 0]):
            continue
        tracking[index] = (
            azure_confidence_to_tracking(state) if header.joint_set == "azure_kinect" else state
        )
    joints = to_kinect_v2_space(raw, header.joint_set, header.units)
    finite = joints[~np.isnan(joints[:, 0])]
    if finite.size and float(np.abs(finite).max()) > MAX_ABS_COORD_M:
        raise FrameFormatError(
            where,
            f"a joint lies {float(np.abs(finite).max()):.0f} m from the sensor: wrong units? "
            f'(declared {header.units!r}; set "units": "mm" for millimetres)',
        )
    return Body(body_id, joints, tracking)


def frame_to_obj(frame: Frame) -> dict[str, Any]:
    """A frame as its JSON object, Kinect v2 names in metres (absent joints left out)."""
    bodies = []
    for body in frame.bodies:
        present = np.flatnonzero(~np.isnan(body.joints[:, 0])).tolist()
        rows, states = body.joints.tolist(), body.tracking.tolist()
        joints = {JOINT_NAMES[i]: rows[i] for i in present}
        tracking = {JOINT_NAMES[i]: states[i] for i in present}
        bodies.append({"id": body.id, "joints": joints, "tracking": tracking})
    return {"t": frame.t, "bodies": bodies}


def encode_frame(frame: Frame) -> str:
    """One frame as one JSON line (without the newline); floats round-trip exactly."""
    return dumps(frame_to_obj(frame))


def encode_header(header: Header = Header()) -> str:
    return dumps(header.to_obj())


def iter_frames(
    lines: Iterable[str | bytes],
    source: str = "",
    on_warning: Callable[[str], None] | None = None,
    header: Header | None = None,
) -> Iterator[Frame]:
    """Parses a stream of lines: optional header first, then frames with strictly increasing t.

    A line without a final newline can only be the last one; if it does not parse, it is a
    recording cut off by a crash or kill, so it is skipped with a warning instead of failing the
    whole replay.
    """
    prefix = f"{source}: " if source else ""
    current = header or Header()
    last_t = -math.inf
    for line_no, line in enumerate(lines, start=1):
        stripped = line.strip()
        if not stripped:
            continue
        frame = fast_line(stripped, current) if line_no > 1 or header is not None else None
        if frame is not None and frame.t > last_t:
            last_t = frame.t
            yield frame
            continue
        where = f"{prefix}line {line_no}"
        terminated = line.endswith(b"\n") if isinstance(line, bytes) else line.endswith("\n")
        try:
            obj = decode_json(stripped, where)
            if line_no == 1 and header is None and is_header(obj):
                current = parse_header(obj, where)
                continue
            frame = frame_from_obj(obj, where, current)
        except FrameFormatError as error:
            if terminated:
                raise
            if on_warning is not None:
                on_warning(f"{where}: truncated last line skipped ({error.problem})")
            return
        if frame.t <= last_t:
            raise FrameFormatError(where, f"t={frame.t} does not increase (previous t={last_t})")
        last_t = frame.t
        yield frame


def read_frames(
    path: str | Path, on_warning: Callable[[str], None] | None = None
) -> Iterator[Frame]:
    """Reads a JSONL recording lazily, a block of frames at a time; errors name file and line.

    Parsing :data:`READ_BLOCK` frames, then handing them over one by one, keeps the parser's
    and the consumer's code and data hot in turn (measured 10-20 % faster on a replay than
    alternating frame by frame). Frames before a bad line are still handed over before its
    error.
    """
    path = Path(path)
    # Bytes, not text: orjson decodes UTF-8 itself, and a bad byte is one line's located error.
    with path.open("rb") as handle:
        frames = iter_frames(handle, source=str(path), on_warning=on_warning)
        while True:
            block: list[Frame] = []
            try:
                for frame in frames:
                    block.append(frame)
                    if len(block) == READ_BLOCK:
                        break
            except FrameFormatError:
                yield from block
                raise
            if not block:
                return
            yield from block


#: Frames parsed ahead by :func:`read_frames` (about 70 kB of frames of one body).
READ_BLOCK = 64
