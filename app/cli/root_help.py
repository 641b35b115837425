"""``pointbot --help``: the command list, drawn with rich's panels and tables alone.

typer's own help renderer imports rich's markdown and traceback support (markdown-it, pygments,
attrs): about 80 ms, more than everything else ``pointbot --help`` needs. The root help only
shows a usage line, one option and the commands' one-line help, so it is drawn here in typer's
layout (rounded panels titled Options and Commands) with the light parts of rich. Each
command's own ``--help`` still comes from typer.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from rich import box
from rich.console import Console
from rich.padding import Padding
from rich.panel import Panel
from rich.table import Table
from rich.text import Text

# typer (0.20 on) vendors its own click as typer._click: commands must be of its kind.
if TYPE_CHECKING:
    from typer import _click as click
else:
    try:
        from typer import _click as click
    except ImportError:  # an older typer uses click itself
        import click

#: The width typer uses (it honours the same environment variables).
_WIDTH = int(os.environ["TERMINAL_WIDTH"]) if os.environ.get("TERMINAL_WIDTH") else None


def print_root_help(ctx: click.Context, description: str, commands: dict[str, str]) -> None:
    """Prints the usage line, ``description``, the ``--help`` option and ``commands``."""
    console = Console(width=_WIDTH, force_terminal=_force_terminal())
    pieces = " ".join(ctx.command.collect_usage_pieces(ctx))
    console.print(Padding(Text(f"Usage: {ctx.command_path} {pieces}", style="bold"), 1))
    console.print(Padding(Text(description), (0, 1, 1, 1)))
    options = Table(box=None, show_header=False, padding=(0, 1), pad_edge=False, expand=True)
    options.add_column(style="bold cyan", no_wrap=True)
    options.add_column(style="bold yellow", no_wrap=True)
    options.add_column(ratio=10)
    options.add_row("--help", "", "Show this message and exit.")
    console.print(_panel(options, "Options"))
    rows = Table(box=None, show_header=False, padding=(0, 1), pad_edge=False, expand=True)
    rows.add_column(style="bold cyan", no_wrap=True)
    rows.add_column(ratio=10)
    for name, help_line in commands.items():
        rows.add_row(name, help_line)
    console.print(_panel(rows, "Commands"))


def _panel(table: Table, title: str) -> Panel:
    return Panel(table, title=title, title_align="left", border_style="dim", box=box.ROUNDED)


def _force_terminal() -> bool | None:
    value = os.environ.get("_TYPER_FORCE_TERMINAL") or os.environ.get("FORCE_COLOR")
    return True if value else None
