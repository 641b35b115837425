"""``pointbot detect``: replay recordings through the recognizer as fast as possible."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from app.cli.options import ConfigOption, PresetOption, SetOption, build_config
from app.device.frame_format import FrameFormatError
from app.device.recordings import RecordingFormat
from app.recognize import write_events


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
    summary = Table(title=f"pointbot detect (preset {config.preset})", title_justify="left")
    for column in ("file", "frames", "seconds", "bodies", "pointing", "per minute"):
        summary.add_column(column, justify="left" if column == "file" else "right")
    out = sys.stdout
    failed = False
    for path in files:
        try:
            result = write_events(
                path,
                config,
                out,
                fmt,
                on_warning=lambda m: err.print(f"warning: {m}", soft_wrap=True),
            )
        except (FrameFormatError, OSError, ValueError) as error:
            err.print(f"[red]error:[/red] {error}", highlight=False, soft_wrap=True)
            failed = True
            continue
        summary.add_row(
            result.name,
            str(result.frames),
            f"{result.seconds:.1f}",
            str(len(result.bodies)),
            str(result.pointing),
            f"{result.per_minute:.2f}",
        )
    out.flush()
    err.print(summary)
    if failed:
        raise typer.Exit(code=2)
