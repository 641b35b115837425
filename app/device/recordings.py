"""Opening recordings by format: pointbot JSONL frames or NTU RGB+D ``.skeleton`` files.

One entry point, :func:`read_recording`, so ``detect``, replay sources and evaluations all accept
the same files and pick the reader the same way (by extension unless told).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Literal

from app.device.frame_format import read_frames
from app.device.ntu import read_ntu
from app.pipeline.skeleton import Frame

RecordingFormat = Literal["auto", "jsonl", "ntu"]
RECORDING_SUFFIXES: dict[str, RecordingFormat] = {
    ".jsonl": "jsonl",
    ".ndjson": "jsonl",
    ".json": "jsonl",
    ".skeleton": "ntu",
}


def recording_format(path: str | Path, fmt: RecordingFormat = "auto") -> RecordingFormat:
    """The format to read ``path`` with: ``fmt`` itself, or from the extension for ``auto``."""
    if fmt != "auto":
        return fmt
    suffix = Path(path).suffix.lower()
    if suffix not in RECORDING_SUFFIXES:
        known = ", ".join(RECORDING_SUFFIXES)
        raise ValueError(
            f"{path}: unknown recording extension {suffix!r} (known: {known}); "
            "pass --format jsonl or --format ntu"
        )
    return RECORDING_SUFFIXES[suffix]


def read_recording(
    path: str | Path,
    fmt: RecordingFormat = "auto",
    on_warning: Callable[[str], None] | None = None,
) -> Iterator[Frame]:
    """Frames of a recording, lazily; errors are ``FrameFormatError`` naming file and line."""
    if recording_format(path, fmt) == "ntu":
        return read_ntu(path)
    return read_frames(path, on_warning=on_warning)
