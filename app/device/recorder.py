"""Recording frames to pointbot's JSONL format, durably.

Every frame is written as one complete line and flushed to the operating system at once, so a
crash or ``kill -9`` of pointbot loses at most the frame being written; the reader skips a cut-off
last line with a warning (:func:`.frame_format.iter_frames`). ``fsync_interval_s`` also forces
the data to disk that often, against power loss (0: after every frame; None: never).
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from types import TracebackType
from typing import IO

from app.device.frame_format import Header, encode_frame, encode_header
from app.pipeline.skeleton import Frame


class FrameRecorder:
    """Appends frames to a JSONL file, with a header line; use as a context manager."""

    def __init__(
        self,
        path: str | Path,
        fsync_interval_s: float | None = 1.0,
        header: Header | None = None,
    ) -> None:
        self.path = Path(path)
        self.fsync_interval_s = fsync_interval_s
        self.frames = 0
        self._last_t: float | None = None
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file: IO[str] | None = self.path.open("w", encoding="utf-8", newline="\n")
        self._last_sync = time.monotonic()
        self._write_line(encode_header(header or Header()))

    def write(self, frame: Frame) -> None:
        """Appends one frame. Non-increasing times are refused: replay would reject the file."""
        if self._last_t is not None and frame.t <= self._last_t:
            raise ValueError(f"frame t={frame.t} does not increase (previous t={self._last_t})")
        self._write_line(encode_frame(frame))
        self._last_t = frame.t
        self.frames += 1

    def _write_line(self, line: str) -> None:
        if self._file is None:
            raise ValueError(f"{self.path}: recorder is closed")
        self._file.write(line + "\n")
        self._file.flush()
        if self.fsync_interval_s is not None:
            now = time.monotonic()
            if now - self._last_sync >= self.fsync_interval_s:
                os.fsync(self._file.fileno())
                self._last_sync = now

    def close(self) -> None:
        if self._file is not None:
            self._file.flush()
            os.fsync(self._file.fileno())
            self._file.close()
            self._file = None

    def __enter__(self) -> FrameRecorder:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
