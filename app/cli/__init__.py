"""The ``pointbot`` command line: one typer app, each command group in a module of its own.

The command modules import numpy, pydantic, the pipeline, uvicorn or viser; importing all of them
to print ``pointbot --help`` or to run one command would make every start-up pay for every
command. So the root group knows each command's name and one-line help from :data:`COMMANDS` and
imports a command's module only when that command is resolved (run, or asked for its own help).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

import typer
from typer.core import TyperCommand, TyperGroup

# typer (0.20 on) vendors its own click as typer._click: commands must be of its kind.
if TYPE_CHECKING:
    from typer import _click as click
else:
    try:
        from typer import _click as click
    except ImportError:  # an older typer uses click itself
        import click

#: command name -> (module that registers it, the one-line help ``pointbot --help`` lists).
#: The help line must match the first line of the command's docstring (a test checks).
COMMANDS: dict[str, tuple[str, str]] = {
    "detect": (
        "app.cli.detect",
        "Writes the gesture events as JSON Lines on stdout and a summary on stderr.",
    ),
    "record": (
        "app.cli.device",
        "Records a source to JSONL (or MCAP by the suffix) until it ends, --seconds/--frames are "
        "reached, or Ctrl-C.",
    ),
    "convert": (
        "app.cli.device",
        "Converts recordings into pointbot's canonical JSONL (Kinect v2 joints, metres) or MCAP.",
    ),
    "send": (
        "app.cli.device",
        "Streams a recording to a running server, as an external tracker would.",
    ),
    "sim": (
        "app.cli.sim",
        "Runs seeded trials of the hallway experiment and prints the results per trial and mean.",
    ),
    "serve": (
        "app.cli.serve",
        "Runs the live app until Ctrl-C or SIGTERM; prints the URLs of the API and the 3D view.",
    ),
    "robot": (
        "app.cli.robot",
        "Follows the drive commands on pointbot/<site>/robots/<follow>/cmd until Ctrl-C.",
    ),
    "bench": (
        "app.cli.bench",
        "Runs the benchmarks one after another and prints each figure against its target.",
    ),
    "eval": (
        "app.cli.evaluate",
        "Reproduce the paper's accuracy tables; measure false positives on recordings.",
    ),
}


def load_commands(module_name: str) -> dict[str, click.Command]:
    """Imports one command module and returns the click commands it registers, by name."""
    module: Any = importlib.import_module(module_name)
    sub = typer.Typer(add_completion=False, pretty_exceptions_enable=False)
    module.register(sub)
    if len(sub.registered_commands) + len(sub.registered_groups) == 1 and not sub.registered_groups:
        # typer turns a one-command app into that command; name it as registered.
        info = sub.registered_commands[0]
        command = typer.main.get_command_from_info(
            info,
            pretty_exceptions_short=True,
            rich_markup_mode=sub.rich_markup_mode,
        )
        _reflow_all(command)
        return {info.name or command.name or "": command}
    group = typer.main.get_group(sub)
    _reflow_all(group)
    return dict(group.commands)


def _reflow_all(command: click.Command) -> None:
    command.help = reflowed(command.help)
    for sub_command in getattr(command, "commands", {}).values():
        _reflow_all(sub_command)


def reflowed(help_text: str | None) -> str | None:
    """A docstring as help: each paragraph on one line, and ``code`` marks as plain text.

    Docstrings are wrapped at the source's line length, and typer's rich help keeps single line
    breaks, so a paragraph printed as written breaks mid-sentence in a terminal of any width.
    A paragraph that starts with click's no-rewrap mark (``\\b``) keeps its lines.
    """
    if help_text is None:
        return None
    paragraphs = (
        p if p.startswith("\b") else " ".join(p.split()) for p in help_text.strip().split("\n\n")
    )
    return "\n\n".join(p.replace("``", "") for p in paragraphs)


class LazyCommandGroup(TyperGroup):
    """A typer group whose commands are imported when resolved, listed from :data:`COMMANDS`."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return list(COMMANDS)

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        loaded = self.commands.get(cmd_name)
        if loaded is not None:
            return loaded
        if cmd_name not in COMMANDS:
            return None
        # Listing only (``pointbot --help``): a placeholder with the one-line help.
        return TyperCommand(cmd_name, help=COMMANDS[cmd_name][1])

    def format_help(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        """The root's help, without importing a command module or typer's markdown renderer."""
        from app.cli.root_help import print_root_help

        print_root_help(ctx, self.help or "", {n: h for n, (_, h) in COMMANDS.items()})

    def resolve_command(
        self, ctx: click.Context, args: list[str]
    ) -> tuple[str | None, click.Command | None, list[str]]:
        if args and args[0] in COMMANDS and args[0] not in self.commands:
            self.commands.update(load_commands(COMMANDS[args[0]][0]))
        elif args and args[0] not in COMMANDS:
            # Let typer suggest a close name from every command, loaded or not.
            for name in COMMANDS:
                self.commands.setdefault(name, TyperCommand(name, help=COMMANDS[name][1]))
        return super().resolve_command(ctx, args)


app = typer.Typer(
    name="pointbot",
    help="Steer a robot by pointing: recognise 3D pointing gestures from body skeletons.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    cls=LazyCommandGroup,
)


@app.callback()
def _root() -> None:
    """Steer a robot by pointing: recognise 3D pointing gestures from body skeletons."""


def main() -> None:
    app()
