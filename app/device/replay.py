"""Replaying a recording (pointbot JSONL or NTU ``.skeleton``) as a frame source.

At recorded speed by default (``speed`` scales it), as fast as possible with ``realtime=False``
(what ``pointbot detect`` and evaluations want), and optionally looping: each pass is shifted in
time so that ``t`` keeps increasing, as the recognizer requires, with one frame interval between
the last frame of a pass and the first of the next.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

from app.device.recordings import RecordingFormat, read_recording, recording_format
from app.device.source import Clock, EndOfStream, PulledSource, Sleep
from app.pipeline.skeleton import Frame


class ReplaySource(PulledSource):
    """A file replayed as a :class:`~app.device.source.FrameSource`."""

    def __init__(
        self,
        path: str | Path,
        fmt: RecordingFormat = "auto",
        realtime: bool = True,
        speed: float = 1.0,
        loop: bool = False,
        clock: Clock | None = None,
        sleep: Sleep | None = None,
    ) -> None:
        self.path = Path(path)
        self.fmt: RecordingFormat = recording_format(self.path, fmt)
        super().__init__(f"replay:{self.path.name}", realtime, speed, clock, sleep)
        self.loop = loop
        self._frames_iter: Iterator[Frame] | None = None
        self._offset = 0.0
        self._pass_first_t: float | None = None
        self._pass_last_t: float | None = None
        self._interval = 1.0 / 30.0
        self._passes = 0
        self._warnings: list[str] = []

    def _open(self) -> None:
        if not self.path.is_file():
            raise FileNotFoundError(f"{self.path}: no such recording")
        self._frames_iter = read_recording(self.path, self.fmt, on_warning=self._warn)

    def _warn(self, message: str) -> None:
        self._warnings.append(message)
        self._counts.last_error = message

    def _next(self) -> Frame:
        assert self._frames_iter is not None
        while True:
            try:
                frame = next(self._frames_iter)
            except StopIteration:
                if not self.loop or self._pass_last_t is None:
                    raise EndOfStream(self.name) from None
                assert self._pass_first_t is not None
                self._offset += self._pass_last_t - self._pass_first_t + self._interval
                self._pass_first_t = self._pass_last_t = None
                self._passes += 1
                self._frames_iter = read_recording(self.path, self.fmt, on_warning=self._warn)
                continue
            if self._pass_first_t is None:
                self._pass_first_t = frame.t
            elif self._pass_last_t is not None and frame.t > self._pass_last_t:
                self._interval = frame.t - self._pass_last_t
            self._pass_last_t = frame.t
            if self._offset == 0.0:
                return frame
            return Frame(frame.t + self._offset, frame.bodies)

    def _close(self) -> None:
        self._frames_iter = None

    def _connected(self) -> bool:
        return self._running and not self._finished

    def _detail(self) -> dict[str, Any]:
        return {
            "path": str(self.path),
            "format": self.fmt,
            "loop": self.loop,
            "passes": self._passes,
            "warnings": list(self._warnings[-5:]),
        }
