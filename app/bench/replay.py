"""Replay throughput: a 10-minute 30 Hz recording through ``pointbot detect``'s engine.

The recording is written once to a temporary JSON Lines file (one synthetic person with sensor
noise, pointing now and then), then replayed by :func:`app.recognize.write_events` (what
``pointbot detect`` runs) with its output sent to a null sink, so the figure includes reading and
parsing the file, the recognizer and encoding every event as JSON, as a user of ``detect`` gets.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any

from app.bench.recognizer import synthetic_stream
from app.config import PointbotConfig
from app.device.frame_format import encode_frame, encode_header, read_frames
from app.pipeline.skeleton import Frame
from app.recognize import write_events


class _NullWriter:
    """A text sink that keeps nothing (the events would otherwise fill memory or a terminal)."""

    def write(self, text: str) -> int:
        return len(text)

    def flush(self) -> None:
        pass

    def isatty(self) -> bool:
        return False


#: Rendering synthetic people costs more than replaying them, so one rendered minute is repeated
#: (time-shifted) to fill the recording; the recognizer sees a person who keeps pointing.
TILE_S = 60.0
FPS = 30.0


def write_recording(path: Path, seconds: float, bodies: int = 1, seed: int = 0) -> int:
    """Writes a synthetic recording of ``seconds``; returns its frame count."""
    tile_s = min(TILE_S, seconds)
    # Half a frame short of the tile's end, so timestamp jitter cannot put a frame of one tile
    # on top of the next tile's first.
    tile = [f for f in synthetic_stream(bodies, tile_s, seed=seed) if f.t < tile_s - 0.5 / FPS]
    count = 0
    with path.open("w", encoding="utf-8") as handle:
        handle.write(encode_header() + "\n")
        offset = 0.0
        while offset < seconds:
            for frame in tile:
                if frame.t + offset >= seconds - 0.5 / FPS:
                    break
                handle.write(encode_frame(Frame(frame.t + offset, frame.bodies)) + "\n")
                count += 1
            offset += tile_s
    return count


def replay_through_detect(path: Path) -> float:
    """Seconds ``pointbot detect FILE`` takes (output discarded)."""
    sink = _NullWriter()
    start = time.perf_counter()
    write_events(path, PointbotConfig(), sink)  # type: ignore[arg-type]  # a text sink
    return time.perf_counter() - start


def bench_replay(seconds: float = 600.0, bodies: int = 1) -> dict[str, Any]:
    """``{"frames_per_s", "parse_frames_per_s", "frames", "recording_s", "file_mb", ...}``."""
    with tempfile.TemporaryDirectory(prefix="pointbot-bench-") as tmp:
        path = Path(tmp) / "replay.jsonl"
        frames = write_recording(path, seconds, bodies)
        size_mb = path.stat().st_size / 1e6
        start = time.perf_counter()
        parsed = sum(1 for _ in read_frames(path))
        parse_s = time.perf_counter() - start
        total_s = replay_through_detect(path)
    return {
        "frames": frames,
        "bodies": bodies,
        "recording_s": seconds,
        "file_mb": round(size_mb, 2),
        "frames_per_s": round(frames / total_s, 1),
        "seconds": round(total_s, 6),
        "realtime_factor": round(seconds / total_s, 1),
        "parse_frames_per_s": round(parsed / parse_s, 1),
    }
