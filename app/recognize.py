"""Recognizing recordings offline: files in, gesture events out, as fast as the CPU allows.

The engine behind ``pointbot detect`` and the replay benchmark, usable from Python::

    for frame, events in recognize_recording("walk.jsonl"):
        for event in events:
            print(event.to_json())

Each call uses a fresh :class:`~app.pipeline.recognizer.Recognizer`, so files do not influence
each other.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

from app.config import PointbotConfig
from app.device.recordings import RecordingFormat, read_recording
from app.pipeline.events import PointingStarted, RecognizerEvent
from app.pipeline.recognizer import Recognizer
from app.pipeline.skeleton import Frame


def recognize_recording(
    path: str | Path,
    config: PointbotConfig | None = None,
    fmt: RecordingFormat = "auto",
    on_warning: Callable[[str], None] | None = None,
) -> Iterator[tuple[Frame, list[RecognizerEvent]]]:
    """Every frame of a recording (.jsonl or NTU .skeleton) with the events it caused.

    Raises :class:`~app.device.frame_format.FrameFormatError` (what and where) on a bad file.
    """
    recognizer = Recognizer(config or PointbotConfig())
    for frame in read_recording(Path(path), fmt, on_warning=on_warning):
        yield frame, recognizer.process(frame)


@dataclass(slots=True)
class RecordingSummary:
    """What ``pointbot detect`` reports per file."""

    name: str
    frames: int = 0
    pointing: int = 0
    first_t: float | None = None
    last_t: float | None = None
    bodies: set[str] = field(default_factory=set)

    @property
    def seconds(self) -> float:
        if self.first_t is None or self.last_t is None:
            return 0.0
        return self.last_t - self.first_t

    @property
    def per_minute(self) -> float:
        return self.pointing / self.seconds * 60.0 if self.seconds > 0 else 0.0


def write_events(
    path: Path,
    config: PointbotConfig,
    out: TextIO,
    fmt: RecordingFormat = "auto",
    on_warning: Callable[[str], None] | None = None,
) -> RecordingSummary:
    """Writes a recording's events to ``out`` as JSON Lines, each with ``source`` (the file)."""
    summary = RecordingSummary(path.name)
    for frame, events in recognize_recording(path, config, fmt, on_warning):
        summary.frames += 1
        summary.first_t = frame.t if summary.first_t is None else summary.first_t
        summary.last_t = frame.t
        summary.bodies.update(b.id for b in frame.bodies)
        for event in events:
            summary.pointing += isinstance(event, PointingStarted)
            out.write(json.dumps({**event.to_json(), "source": path.name}) + "\n")
    return summary
