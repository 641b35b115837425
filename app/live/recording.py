"""Recording what the pipeline sees, started and stopped from the API or the GUI.

The loop thread writes every frame it processes through the durable
:class:`~app.device.recorder.FrameRecorder` (one flushed JSONL line per frame), so a recording
replays exactly what the recognizer saw, whatever the source.

A write that fails (a full disk, a file-size limit, a vanished directory) ends the recording at
once and cleanly: the file is closed as far as the system lets it, keeps every complete line
written before (a cut-off last line is skipped on replay), the status says ``recording_failed``
with the reason, and a ``recording_failed`` event goes on the bus. The pipeline goes on, and the
next start works as usual.
"""

from __future__ import annotations

import contextlib
import logging
import re
import threading
import time
from pathlib import Path
from typing import Any

from app.device.recorder import FrameRecorder
from app.pipeline.events import RecordingFailed
from app.pipeline.skeleton import Frame

log = logging.getLogger("pointbot.recording")

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,80}$")


class RecordingWriteError(OSError):
    """A write failed and the recording was ended; ``details`` say which file, what is kept."""

    def __init__(self, details: dict[str, Any]) -> None:
        super().__init__(f"{details['path']}: {details['message']}")
        self.details = details


def recording_failed_event(sink: object, error: Exception, t: float) -> RecordingFailed:
    """The ``recording_failed`` event for a frame sink's failure (any sink, any error)."""
    details = getattr(error, "details", None)
    if not isinstance(details, dict):
        log.error("frame sink %s failed: %s", type(sink).__name__, error)
        details = {"message": f"{type(error).__name__}: {error}"}
    return RecordingFailed(
        t=t,
        path=details.get("path"),
        frames=int(details.get("frames", 0)),
        message=str(details.get("message", "")),
    )


class RecordingManager:
    """Owns the recordings directory and the one active recorder, if any."""

    def __init__(self, directory: str | Path = "recordings") -> None:
        self.directory = Path(directory)
        self._lock = threading.Lock()
        self._recorder: _Recorder | None = None
        self.skipped = 0
        self.failure: dict[str, Any] | None = None
        """The last recording's failure (path, frames kept, error), until the next start."""

    def start(self, name: str | None = None) -> dict[str, Any]:
        """Starts a new recording (stopping a running one); raises ValueError on a bad name."""
        stem = name or time.strftime("pointbot-%Y%m%d-%H%M%S")
        if stem.endswith(".jsonl"):
            stem = stem[: -len(".jsonl")]
        if not _NAME.match(stem):
            raise ValueError(
                f"name: {stem!r} must be 1-81 letters, digits, '_', '.' or '-' (no paths)"
            )
        path = self.directory / f"{stem}.jsonl"
        if path.exists():
            raise ValueError(f"name: {path.name} exists already")
        with self._lock:
            self._close_locked()
            try:
                self._recorder = _Recorder(path)
            except OSError as error:
                raise ValueError(f"name: cannot create {path.name}: {error}") from None
            self.skipped = 0
            self.failure = None
        return self.status()

    def write(self, frame: Frame) -> None:
        """Called by the loop thread for every frame; a no-op while not recording."""
        with self._lock:
            recorder = self._recorder
            if recorder is None:
                return
            if recorder.frames and frame.t <= recorder.last_t:
                self.skipped += 1  # the stream restarted (a looping replay): keep the file valid
                return
            try:
                recorder.write(frame)
            except Exception as error:  # the disk is full or gone: end it, keep what is there
                failure = self._fail_locked(recorder, error)
            else:
                recorder.last_t = frame.t
                return
        log.warning("recording %s failed: %s", failure["path"], failure["message"])
        raise RecordingWriteError(failure)

    def _fail_locked(self, recorder: _Recorder, error: Exception) -> dict[str, Any]:
        self._recorder = None
        with contextlib.suppress(Exception):  # flushing what is left fails the same way
            recorder.close()
        recorder.abandon()
        self.failure = {
            "path": str(recorder.path),
            "frames": recorder.frames,
            "message": f"{type(error).__name__}: {error}",
        }
        return self.failure

    def stop(self) -> dict[str, Any]:
        with self._lock:
            status = self._status_locked()
            self._close_locked()
        return {**status, "recording": False}

    def status(self) -> dict[str, Any]:
        with self._lock:
            return self._status_locked()

    def list(self) -> list[dict[str, Any]]:
        if not self.directory.is_dir():
            return []
        files = [p for p in self.directory.glob("*.jsonl") if p.is_file()]
        files.sort(key=lambda p: p.stat().st_mtime, reverse=True)
        return [
            {"name": p.name, "bytes": p.stat().st_size, "modified": p.stat().st_mtime}
            for p in files
        ]

    def _status_locked(self) -> dict[str, Any]:
        recorder = self._recorder
        if recorder is None:
            if self.failure is not None:
                return {
                    "recording": False,
                    "path": self.failure["path"],
                    "frames": self.failure["frames"],
                    "error": "recording_failed",
                    "message": self.failure["message"],
                }
            return {"recording": False, "path": None, "frames": 0}
        return {"recording": True, "path": str(recorder.path), "frames": recorder.frames}

    def _close_locked(self) -> None:
        recorder, self._recorder = self._recorder, None
        if recorder is None:
            return
        try:
            recorder.close()
        except Exception as error:  # stop and shutdown must work even on a full disk
            recorder.abandon()
            self.failure = {
                "path": str(recorder.path),
                "frames": recorder.frames,
                "message": f"{type(error).__name__}: {error}",
            }
            log.warning("recording %s: closing failed: %s", recorder.path, error)


class _Recorder(FrameRecorder):
    """The durable recorder, remembering the last written t (to skip a restarted stream)."""

    last_t: float = float("-inf")

    def abandon(self) -> None:
        """Closes the file descriptor without flushing (what is buffered cannot be written)."""
        handle, self._file = self._file, None
        if handle is not None:
            with contextlib.suppress(Exception):
                handle.close()
            raw = getattr(getattr(handle, "buffer", None), "raw", None)
            with contextlib.suppress(Exception):
                if raw is not None:
                    raw.close()
