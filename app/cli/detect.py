"""``pointbot detect``: replay recordings through the recognizer as fast as possible."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from app.cli.errors import report
from app.cli.options import ConfigOption, PresetOption, SetOption, build_config
from app.cli.tables import COMPACT, print_compact
from app.device.recordings import RecordingFormat, read_recording
from app.frame_format import FrameFormatError
from app.pipeline.recognizer import Recognizer


def register(app: typer.Typer) -> None:
    app.command("detect")(detect)


def detect(
    files: Annotated[
        list[Path], typer.Argument(help="Recordings: .jsonl frames or NTU .skeleton.")
    ],
    preset: PresetOption = None,
    config_file: ConfigOption = None,
    overrides: SetOption = None,
    fmt: Annotated[
        RecordingFormat, typer.Option("--format", help="File format; auto goes by extension.")
    ] = "auto",
) -> None:
    """Writes the gesture events as JSON Lines on stdout and a summary on stderr.

    Each file is replayed with a fresh recognizer, so files do not influence each other; every
    event carries ``source``, the file it came from.
    """
    config = build_config(config_file, preset, overrides)
    err = Console(stderr=True)
    summary = Table(
        title=f"pointbot detect (preset {config.preset})", title_justify="left", **COMPACT
    )
    summary.add_column("file", no_wrap=True)  # a file name is never cut
    for column in ("frames", "seconds", "bodies", "pointing", "per min"):
        summary.add_column(column, justify="right", no_wrap=True)
    out = sys.stdout
    failed = False
    for path in files:
        recognizer = Recognizer(config)
        frames = pointing = 0
        first_t = last_t = None
        bodies: set[str] = set()
        try:
            for frame in read_recording(
                path, fmt, on_warning=lambda m: err.print(f"warning: {m}", soft_wrap=True)
            ):
                frames += 1
                first_t = frame.t if first_t is None else first_t
                last_t = frame.t
                bodies.update(b.id for b in frame.bodies)
                for event in recognizer.process(frame):
                    pointing += event["type"] == "pointing_started"
                    out.write(json.dumps({**event, "source": path.name}) + "\n")
        except (FrameFormatError, OSError, ValueError) as error:
            report(str(error))
            failed = True
            continue
        seconds = (last_t - first_t) if first_t is not None and last_t is not None else 0.0
        per_minute = pointing / seconds * 60.0 if seconds > 0 else 0.0
        summary.add_row(
            path.name,
            str(frames),
            f"{seconds:.1f}",
            str(len(bodies)),
            str(pointing),
            f"{per_minute:.2f}",
        )
    out.flush()
    if failed:  # the errors above are the last word: no table that looks like a result
        raise typer.Exit(code=2)
    print_compact(err, summary)
