"""Replay throughput: a 10-minute 30 Hz recording through ``pointbot detect``'s engine.

The recording is written once to a temporary JSON Lines file (one synthetic person with sensor
noise, pointing now and then), then replayed by :func:`app.recognize.write_events` (what
``pointbot detect`` runs) with its output sent to a null sink, so the figure includes reading and
parsing the file, the recognizer and encoding every event as JSON, as a user of ``detect`` gets.
The same command is also timed in a fresh interpreter (``command_s``, ``startup_s``), so the
interpreter's start and the imports are reported too.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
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


#: In-process passes over the recording (see :data:`app.bench.recognizer.PASSES`). A pass takes
#: about 2.5 s, and a shared machine has spells of 2 to 7 s in which everything runs 1.3 to 1.6
#: times slower: five passes outlast such a spell, so the fastest is seldom in one.
PASSES = 5


def bench_replay(seconds: float = 600.0, bodies: int = 1, passes: int = PASSES) -> dict[str, Any]:
    """``{"frames_per_s", "parse_frames_per_s", "frames", "recording_s", "file_mb", ...}``.

    ``frames_per_s`` is measured in this process (the engine of ``detect``, the fastest of
    ``passes`` passes; ``frames_per_s_median`` the median pass); ``command_s`` is
    the whole command in a fresh interpreter (start-up, imports and all), and ``startup_s`` the
    same command on a recording without frames: what every ``pointbot detect`` pays first.
    """
    with tempfile.TemporaryDirectory(prefix="pointbot-bench-") as tmp:
        path = Path(tmp) / "replay.jsonl"
        frames = write_recording(path, seconds, bodies)
        size_mb = path.stat().st_size / 1e6
        parse_times, replay_times = [], []
        for _ in range(passes):  # the fastest pass: another job's burst slows only one
            start = time.perf_counter()
            parsed = sum(1 for _ in read_frames(path))
            parse_times.append(time.perf_counter() - start)
            replay_times.append(replay_through_detect(path))
        parse_s, total_s = min(parse_times), min(replay_times)
        empty = Path(tmp) / "empty.jsonl"
        empty.write_text(encode_header() + "\n", encoding="utf-8")
        startup_s = _command_s(empty)
        command_s = _command_s(path)
    return {
        "frames": frames,
        "bodies": bodies,
        "recording_s": seconds,
        "file_mb": round(size_mb, 2),
        "frames_per_s": round(frames / total_s, 1),
        "frames_per_s_median": round(frames / statistics.median(replay_times), 1),
        "passes": passes,
        "seconds": round(total_s, 6),
        "realtime_factor": round(seconds / total_s, 1),
        "parse_frames_per_s": round(parsed / parse_s, 1),
        "command_s": round(command_s, 4),
        "command_frames_per_s": round(frames / command_s, 1),
        "startup_s": round(startup_s, 4),
    }


def _command_s(path: Path) -> float:
    """Wall seconds of ``python -m app detect FILE`` in a fresh interpreter, output discarded."""
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "app", "detect", str(path)],
        cwd=Path(__file__).resolve().parents[2],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        check=True,
    )
    return time.perf_counter() - start
