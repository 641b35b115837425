"""Recognize the pointing gestures in a recording, without a server.

    python examples/00_recognize_recording.py walk.jsonl      # .jsonl frames or NTU .skeleton
    python examples/00_recognize_recording.py                 # records a scripted scene first

Every event is a typed dataclass (``app.pipeline.events``); ``to_json()`` is the JSON that
``pointbot detect`` and the server's API send.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

from app.config import preset_config
from app.device import FrameRecorder, iter_frames, open_source_spec
from app.pipeline import PointingEnded, PointingStarted, Recognizer


def record_scene(path: Path) -> None:
    """A scripted synthetic scene (one operator pointing seven ways) as a JSONL recording."""
    with FrameRecorder(path) as recorder:
        for frame in iter_frames(open_source_spec("scenario:pointing", realtime=False)):
            recorder.write(frame)


def main() -> None:
    parser = argparse.ArgumentParser(description="Recognize the gestures in a recording.")
    parser.add_argument("recording", nargs="?", type=Path, help=".jsonl or .skeleton file")
    parser.add_argument("--preset", default="robust", choices=("robust", "paper"))
    parser.add_argument("--json", action="store_true", help="print every event as JSON")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        path = args.recording
        if path is None:
            path = Path(tmp) / "scene.jsonl"
            record_scene(path)
        recognizer = Recognizer(preset_config(args.preset))
        source = open_source_spec(f"replay:{path}", realtime=False)
        gestures = 0
        for frame in iter_frames(source):
            for event in recognizer.process(frame):
                if args.json:
                    print(json.dumps(event.to_json()))
                elif isinstance(event, PointingStarted):
                    gestures += 1
                    print(f"{event.t:7.2f} s  {event.body_id} points {event.compass:>2} "
                          f"({event.heading_deg:5.1f}°) with the {event.arm} arm, "
                          f"speed {event.speed:.2f} px/s")  # fmt: skip
                elif isinstance(event, PointingEnded):
                    print(f"{event.t:7.2f} s  ended ({event.reason}, {event.duration_s:.1f} s)")
        print(f"{gestures} gestures in {path.name}")


if __name__ == "__main__":
    main()
