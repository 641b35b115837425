"""Recording what the pipeline sees, started and stopped from the API or the GUI.

The loop thread writes every frame it processes through the durable
:class:`~app.device.recorder.FrameRecorder` (one flushed JSONL line per frame), so a recording
replays exactly what the recognizer saw, whatever the source.
"""

from __future__ import annotations

import re
import threading
import time
from pathlib import Path
from typing import Any

from app.device.recorder import FrameRecorder
from app.pipeline.skeleton import Frame

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,80}$")


class RecordingManager:
    """Owns the recordings directory and the one active recorder, if any."""

    def __init__(self, directory: str | Path = "recordings") -> None:
        self.directory = Path(directory)
        self._lock = threading.Lock()
        self._recorder: _Recorder | None = None
        self.skipped = 0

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
            self._recorder = _Recorder(path)
            self.skipped = 0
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
            recorder.write(frame)
            recorder.last_t = frame.t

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
            return {"recording": False, "path": None, "frames": 0}
        return {"recording": True, "path": str(recorder.path), "frames": recorder.frames}

    def _close_locked(self) -> None:
        if self._recorder is not None:
            self._recorder.close()
            self._recorder = None


class _Recorder(FrameRecorder):
    """The durable recorder, remembering the last written t (to skip a restarted stream)."""

    last_t: float = float("-inf")
