"""False positives measured, not guessed: pointing events per minute of non-pointing activity.

Every recording is read once and replayed through a fresh recognizer per preset, so the presets
see identical frames. A recording of people clapping, reading or drinking should produce no
``pointing_started`` at all; the rate per minute is the figure to compare presets by.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from app.config import PRESETS, PointbotConfig, preset_config
from app.device.recordings import RecordingFormat, read_recording
from app.pipeline.events import PointingStarted
from app.pipeline.recognizer import Recognizer
from app.pipeline.skeleton import Frame


def recording_seconds(frames: Sequence[Frame]) -> float:
    """Span from the first to the last frame plus one frame period (each frame covers one)."""
    if not frames:
        return 0.0
    if len(frames) == 1:
        return 0.0
    span = frames[-1].t - frames[0].t
    return span + span / (len(frames) - 1)


def pointing_events(frames: Sequence[Frame], config: PointbotConfig) -> list[dict[str, Any]]:
    recognizer = Recognizer(config)
    events = []
    for frame in frames:
        events += [e for e in recognizer.process(frame) if isinstance(e, PointingStarted)]
    return events


def _per_minute(events: int, seconds: float) -> float | None:
    return round(events / seconds * 60.0, 3) if seconds > 0 else None


def evaluate_negatives(
    paths: Sequence[Path],
    presets: Sequence[str] = tuple(PRESETS),
    fmt: RecordingFormat = "auto",
    on_warning: Callable[[str], None] | None = None,
    progress: Callable[[int], None] | None = None,
) -> dict[str, Any]:
    """``{"presets": {p: {events, per_minute}}, "files": {name: {...}}, "seconds", "frames"}``.

    Raises the reader's error (FrameFormatError, OSError) for a file that cannot be read.
    """
    configs = {name: preset_config(name) for name in presets}  # type: ignore[arg-type]
    files: dict[str, Any] = {}
    totals = dict.fromkeys(presets, 0)
    total_seconds = 0.0
    total_frames = 0
    for path in paths:
        frames = list(read_recording(path, fmt, on_warning=on_warning))
        seconds = recording_seconds(frames)
        entry: dict[str, Any] = {
            "frames": len(frames),
            "seconds": round(seconds, 3),
            "bodies": len({b.id for f in frames for b in f.bodies}),
        }
        for name, config in configs.items():
            events = pointing_events(frames, config)
            totals[name] += len(events)
            entry[name] = {
                "events": len(events),
                "per_minute": _per_minute(len(events), seconds),
                "at_s": [round(e["t"] - frames[0].t, 3) for e in events],
                "arms": [e["arm"] for e in events],
            }
        key = path.name if path.name not in files else str(path)
        files[key] = entry
        total_seconds += seconds
        total_frames += len(frames)
        if progress is not None:
            progress(1)
    return {
        "presets": {
            name: {"events": totals[name], "per_minute": _per_minute(totals[name], total_seconds)}
            for name in presets
        },
        "files": files,
        "seconds": round(total_seconds, 3),
        "frames": total_frames,
    }
