"""Where ``pointbot record`` and ``convert`` write: a recorder chosen by the file's suffix.

JSONL gets the plain, crash-safe frame recorder; MCAP also carries the events the recognizer
finds in the frames (and, through the MCAP writer, the ROS 2 pointing messages), so a bag opened
in Foxglove shows the gestures beside the skeletons.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from app.config import PointbotConfig
from app.device.recorder import FrameRecorder
from app.pipeline.skeleton import Frame


def open_recorder(
    path: Path, fsync_interval_s: float | None = 1.0, config: PointbotConfig | None = None
) -> Any:
    """A frame recorder by suffix: MCAP (frames, the events the recognizer finds with
    ``config``, incl. its sensor pose, and the ROS 2 pointing messages) or JSONL."""
    if path.suffix.lower() == ".mcap":
        from app.device.mcap_recording import McapRecorder
        from app.pipeline.recognizer import Recognizer

        return AnnotatedRecorder(McapRecorder(path), Recognizer(config))
    return FrameRecorder(path, fsync_interval_s=fsync_interval_s)


class AnnotatedRecorder:
    """An MCAP recorder that also writes the events the recognizer finds in the frames."""

    def __init__(self, recorder: Any, recognizer: Any) -> None:
        self.recorder = recorder
        self.recognizer = recognizer

    @property
    def frames(self) -> int:
        return self.recorder.frames

    def write(self, frame: Frame) -> None:
        self.recorder.write(frame)
        for event in self.recognizer.process(frame):
            self.recorder.write_event(event)

    def __enter__(self) -> AnnotatedRecorder:
        return self

    def __exit__(self, *_: object) -> None:
        # A recording that ends mid-gesture closes it, as ``detect`` does on the same file.
        for event in self.recognizer.finish():
            self.recorder.write_event(event)
        self.recorder.close()
