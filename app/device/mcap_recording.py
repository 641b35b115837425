"""MCAP recordings: frames and events as JSON channels, pointing as ROS 2 messages.

MCAP is the ROS 2 bag format Foxglove opens. A pointbot MCAP file has:

- ``/pointbot/frames`` (JSON, schema ``pointbot.Frame``): every frame, exactly the object of a
  JSONL line, so replaying an MCAP file gives the same events as its JSONL twin;
- ``/pointbot/events`` (JSON, schema ``pointbot.Event``): the recognizer's events;
- ``/pointbot/pointing/target`` (``geometry_msgs/msg/PoseStamped``, CDR) and
  ``/pointbot/pointing/ray`` (``visualization_msgs/msg/Marker``, CDR) for every pointing start
  and update, in the ``map`` frame (:mod:`app.interop.ros`).

Log times are the frames' ``t`` in nanoseconds. Chunks are small and written as they fill, so
a recording cut off by a crash keeps every complete chunk; :func:`read_mcap_frames` reads in
file order without needing the summary at the end.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

import orjson

from app.device.frame_format import FrameFormatError, frame_from_obj, frame_to_obj
from app.pipeline.skeleton import Frame

FRAMES_TOPIC = "/pointbot/frames"
EVENTS_TOPIC = "/pointbot/events"
TARGET_TOPIC = "/pointbot/pointing/target"
RAY_TOPIC = "/pointbot/pointing/ray"

FRAME_SCHEMA: dict[str, Any] = {
    "title": "pointbot.Frame",
    "description": "One skeleton frame (docs: README, the frame format).",
    "type": "object",
    "required": ["t", "bodies"],
    "properties": {
        "t": {"type": "number", "description": "seconds, increasing"},
        "bodies": {
            "type": "array",
            "items": {
                "type": "object",
                "required": ["id", "joints"],
                "properties": {
                    "id": {"type": "string"},
                    "joints": {
                        "type": "object",
                        "additionalProperties": {
                            "type": "array",
                            "items": {"type": "number"},
                            "minItems": 3,
                            "maxItems": 3,
                        },
                    },
                    "tracking": {
                        "type": "object",
                        "additionalProperties": {"type": "integer", "minimum": 0, "maximum": 2},
                    },
                },
            },
        },
    },
}
EVENT_SCHEMA: dict[str, Any] = {
    "title": "pointbot.Event",
    "description": "A gesture event (README: Events; map-frame fields: docs/interop.md).",
    "type": "object",
    "required": ["type", "t"],
    "properties": {
        "type": {"type": "string"},
        "t": {"type": "number"},
        "body_id": {"type": ["string", "null"]},
        "sensor_id": {"type": "string"},
        "heading_deg": {"type": "number"},
        "map_heading_deg": {"type": "number"},
        "map_direction": {"type": "array", "items": {"type": "number"}},
        "map_ray": {"type": "object"},
        "map_floor_hit": {"type": "array", "items": {"type": "number"}},
    },
}


def _ns(t: float) -> int:
    return max(0, round(t * 1e9))


class McapRecorder:
    """Writes frames (and optionally events) to an MCAP file; a context manager."""

    def __init__(self, path: str | Path, chunk_size: int = 64 * 1024) -> None:
        from mcap.writer import CompressionType, Writer

        from app.interop.ros import (
            MARKER,
            MARKER_DEF,
            POSE_STAMPED,
            POSE_STAMPED_DEF,
            PointingMessages,
        )

        self.path = Path(path)
        self._file: IO[bytes] = self.path.open("wb")
        self._writer = Writer(self._file, chunk_size=chunk_size, compression=CompressionType.ZSTD)
        self._writer.start(profile="ros2", library="pointbot")
        frame_schema = self._writer.register_schema(
            "pointbot.Frame", "jsonschema", json.dumps(FRAME_SCHEMA).encode()
        )
        event_schema = self._writer.register_schema(
            "pointbot.Event", "jsonschema", json.dumps(EVENT_SCHEMA).encode()
        )
        pose_schema = self._writer.register_schema(
            POSE_STAMPED, "ros2msg", POSE_STAMPED_DEF.encode()
        )
        marker_schema = self._writer.register_schema(MARKER, "ros2msg", MARKER_DEF.encode())
        self._channels = {
            "frames": self._writer.register_channel(FRAMES_TOPIC, "json", frame_schema),
            "events": self._writer.register_channel(EVENTS_TOPIC, "json", event_schema),
            "target": self._writer.register_channel(TARGET_TOPIC, "cdr", pose_schema),
            "ray": self._writer.register_channel(RAY_TOPIC, "cdr", marker_schema),
        }
        self._ros = PointingMessages()
        self._sequence = 0
        self.frames = 0
        self.events = 0
        self._closed = False
        self._last_t: float | None = None

    def _add(self, channel: str, t: float, data: bytes) -> None:
        self._sequence += 1
        self._writer.add_message(
            self._channels[channel], log_time=_ns(t), data=data, publish_time=_ns(t),
            sequence=self._sequence,
        )  # fmt: skip

    def write(self, frame: Frame) -> None:
        """Appends one frame. Non-increasing times are refused: replay would reject the file."""
        if self._last_t is not None and frame.t <= self._last_t:
            raise ValueError(f"frame t={frame.t} does not increase (previous t={self._last_t})")
        self._last_t = frame.t
        self._add("frames", frame.t, orjson.dumps(frame_to_obj(frame)))
        self.frames += 1

    def write_event(self, event: Any) -> None:
        """Appends one event (a typed event, or its wire dict) and its ROS 2 pointing messages."""
        if hasattr(event, "to_json"):
            event = event.to_json()
        t = float(event.get("t") or 0.0)
        self._add("events", t, orjson.dumps(event, option=orjson.OPT_SERIALIZE_NUMPY))
        self.events += 1
        if event.get("type") in ("pointing_started", "pointing_updated"):
            encoded = self._ros.encode(event)
            if encoded is not None:
                self._add("target", t, encoded[0])
                self._add("ray", t, encoded[1])

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        try:
            self._writer.finish()
        finally:
            self._file.close()

    def stop(self) -> None:
        self.close()

    def __enter__(self) -> McapRecorder:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()


def read_mcap_frames(path: str | Path) -> Iterator[Frame]:
    """The frames channel of an MCAP file, in file order; errors name the file and message."""
    from mcap.exceptions import McapError
    from mcap.reader import NonSeekingReader

    name = str(path)
    with Path(path).open("rb") as stream:
        reader = NonSeekingReader(stream, validate_crcs=True)
        index = 0
        last_t: float | None = None
        try:
            for _schema, channel, message in reader.iter_messages(
                topics=[FRAMES_TOPIC], log_time_order=False
            ):
                index += 1
                where = f"{name}: {channel.topic} message {index}"
                try:
                    obj = orjson.loads(message.data)
                except orjson.JSONDecodeError as error:
                    raise FrameFormatError(where, f"not JSON: {error}") from None
                frame = frame_from_obj(obj, where)
                if last_t is not None and frame.t <= last_t:
                    raise FrameFormatError(where, f"t={frame.t} does not increase (was {last_t})")
                last_t = frame.t
                yield frame
        except (McapError, EOFError) as error:
            if index == 0:
                raise FrameFormatError(name, f"not a readable MCAP file: {error}") from None
            # A recording cut off by a crash: every complete chunk was delivered.
            return
