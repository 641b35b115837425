"""How the command line reports a failure: what went wrong and where, then how to fix it.

Every command prints errors through :func:`fail` so they look the same, are never read as rich
markup (messages quote JSON such as ``[x, y, z]``), and end the command with a non-zero exit
before any results table is printed.
"""

from __future__ import annotations

from pathlib import Path
from typing import NoReturn

import typer
from rich.console import Console
from rich.markup import escape

#: Error output: stderr, never wrapped mid-path, no syntax highlighting of numbers.
stderr = Console(stderr=True, soft_wrap=True, highlight=False)


def report(message: str, fix: str | None = None) -> None:
    """Prints ``error: MESSAGE`` and, when given, a ``fix:`` line below it."""
    stderr.print(f"[red]error:[/red] {escape(message)}")
    if fix:
        stderr.print(f"  [bold]fix:[/bold] {escape(fix)}")


def fail(message: str, fix: str | None = None, code: int = 2) -> NoReturn:
    """Reports the error and exits with ``code``."""
    report(message, fix)
    raise typer.Exit(code)


def connection_fix(url: str) -> str:
    """What to do when nothing answers at ``url`` (a pointbot server's ingest endpoint)."""
    return (
        "start the server first, in another terminal (pointbot serve --source ingest), "
        "or pass --url with the address it printed"
    )


def require_recording(path: Path, option: str = "") -> None:
    """Fails unless ``path`` is an existing file, before anything is started or connected."""
    where = f"{option}{path}" if option.endswith(":") else f"{option} {path}".strip()
    if path.is_dir():
        fail(f"{where}: is a directory", "pass the recordings in it, e.g. DIR/*.jsonl")
    if not path.exists():
        fail(
            f"{where}: no such file",
            "check the path (recordings are .jsonl frames or NTU .skeleton files)",
        )
