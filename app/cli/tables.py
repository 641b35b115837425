"""Result tables that fit an 80-column terminal: no vertical rules, two spaces between columns.

rich, squeezed, would cut cells ("S001C001P001R0…") and break headers mid-word ("path_lengt h").
:func:`compact` instead gives every column the width of its widest cell and lets only headers
give way, between words (``paper`` / ``mean°``).
"""

from __future__ import annotations

from typing import Any

from rich import box
from rich.console import Console
from rich.table import Table
from rich.text import Text

#: Keyword arguments for :class:`rich.table.Table`: a header rule only, one space between columns.
COMPACT: dict[str, Any] = {"box": box.SIMPLE_HEAD, "padding": (0, 1, 0, 0), "show_edge": False}


def _cell_width(cell: object) -> int:
    if isinstance(cell, Text):
        return cell.cell_len
    if isinstance(cell, str):
        return Text.from_markup(cell).cell_len
    return 0


def compact(table: Table, width: int = 80) -> Table:
    """The same table drawn the compact way, its column widths fixed to fit ``width``."""
    table.box = COMPACT["box"]
    table.padding = COMPACT["padding"]
    table.show_edge = False
    cells = [max((_cell_width(c) for c in column.cells), default=0) for column in table.columns]
    headers = [_cell_width(column.header) for column in table.columns]
    words = [
        max((len(w) for w in str(column.header).split()), default=0) for column in table.columns
    ]
    widths = [max(c, h) for c, h in zip(cells, headers, strict=True)]
    budget = width - (2 * len(widths) - 1)  # padding after each column, a rule between
    # Narrow the columns whose header is wider than their cells, biggest saving first.
    for index in sorted(range(len(widths)), key=lambda i: cells[i] - headers[i]):
        if sum(widths) <= budget:
            break
        widths[index] = max(cells[index], words[index])
    for column, column_width in zip(table.columns, widths, strict=True):
        column.width = column_width
        column.no_wrap = False
        column.overflow = "fold"
    return table


def print_compact(console: Console, table: Table) -> None:
    """Prints ``table`` compact; wider than the terminal only when a cell itself is wider.

    Cells are never cut: a table whose cells alone exceed the terminal is drawn at its natural
    width (the terminal wraps the lines; a pipe or file keeps them whole).
    """
    compact(table, console.width)
    needed = sum(c.width or 0 for c in table.columns) + 2 * len(table.columns) - 1
    if needed <= console.width:
        console.print(table)
        return
    terminal = console.width
    console.width = needed  # print() alone never goes beyond the console's width
    try:
        console.print(table)
    finally:
        console.width = terminal
