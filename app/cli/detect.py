"""``pointbot detect``: replay recordings through the recognizer as fast as possible."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from app.cli.errors import report
from app.cli.options import ConfigOption, PresetOption, SetOption, build_config
from app.cli.tables import COMPACT, print_compact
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
    summary = Table(
        title=f"pointbot detect (preset {config.preset})", title_justify="left", **COMPACT
    )
    summary.add_column("file", no_wrap=True)  # a file name is never cut
    for column in ("frames", "seconds", "bodies", "pointing", "per min"):
        summary.add_column(column, justify="right", no_wrap=True)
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
            report(str(error))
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
    if failed:  # the errors above are the last word: no table that looks like a result
        raise typer.Exit(code=2)
    print_compact(err, summary)
