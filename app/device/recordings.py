"""Opening recordings by format: pointbot JSONL frames, MCAP, or NTU RGB+D ``.skeleton`` files.

One entry point, :func:`read_recording`, so ``detect``, replay sources and evaluations all accept
the same files and pick the reader the same way (by extension unless told).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Literal

from app.device.frame_format import FrameFormatError, read_frames
from app.device.ntu import read_ntu
from app.pipeline.skeleton import Frame

RecordingFormat = Literal["auto", "jsonl", "ntu", "mcap"]
RECORDING_SUFFIXES: dict[str, RecordingFormat] = {
    ".jsonl": "jsonl",
    ".ndjson": "jsonl",
    ".json": "jsonl",
    ".skeleton": "ntu",
    ".mcap": "mcap",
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
    """Frames of a recording, lazily; errors are ``FrameFormatError`` naming file and line.

    A file that is missing, unreadable or not text fails the same way, naming the file and what
    to do, instead of a bare ``[Errno 2]`` or codec error.
    """
    kind = recording_format(path, fmt)
    if kind == "ntu":
        return _explained(path, read_ntu(path))
    if kind == "mcap":
        from app.device.mcap_recording import read_mcap_frames

        return _explained(path, read_mcap_frames(path))
    return _explained(path, read_frames(path, on_warning=on_warning))


def _explained(path: str | Path, frames: Iterator[Frame]) -> Iterator[Frame]:
    delivered = False
    try:
        for frame in frames:
            delivered = True
            yield frame
    except UnicodeDecodeError as error:
        raise _not_text(path, error.object[error.start]) from None
    except FrameFormatError:
        # JSONL is read as bytes, so a binary file fails as a malformed first line: say what
        # it is instead (a text recording with one bad line later keeps its located error).
        byte = None if delivered else _first_non_utf8_byte(path)
        if byte is not None:
            raise _not_text(path, byte) from None
        raise
    except FileNotFoundError:
        raise FrameFormatError(
            str(path),
            "no such file; check the path (recordings are .jsonl, .mcap or .skeleton files)",
        ) from None
    except IsADirectoryError:
        raise FrameFormatError(
            str(path), "is a directory; pass the recordings in it, e.g. DIR/*.jsonl"
        ) from None
    except PermissionError:
        raise FrameFormatError(str(path), "permission denied; check the file's mode") from None
    except OSError as error:
        raise FrameFormatError(str(path), f"cannot read: {error.strerror or error}") from None


def _not_text(path: str | Path, byte: int) -> FrameFormatError:
    return FrameFormatError(
        str(path),
        f"not a text recording (byte 0x{byte:02x} is not UTF-8); "
        "expected pointbot JSONL frames, an MCAP recording or an NTU RGB+D .skeleton file",
    )


def _first_non_utf8_byte(path: str | Path, limit: int = 65536) -> int | None:
    """The first byte of the file's head that is not UTF-8, or None (text, or unreadable)."""
    try:
        with open(path, "rb") as handle:
            head = handle.read(limit)
    except OSError:
        return None
    try:
        head.decode("utf-8")
    except UnicodeDecodeError as error:
        if error.reason != "unexpected end of data":  # a character cut by the read limit
            return head[error.start]
    return None
