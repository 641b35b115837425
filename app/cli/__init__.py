"""The ``pointbot`` command line: one typer app, each command group in a module of its own."""

from __future__ import annotations

import typer

from app.cli import bench, detect, device, evaluate, robot, serve, sim

app = typer.Typer(
    name="pointbot",
    help="Steer a robot by pointing: recognise 3D pointing gestures from body skeletons.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


@app.callback()
def _root() -> None:
    """Steer a robot by pointing: recognise 3D pointing gestures from body skeletons."""


for module in (detect, device, sim, serve, robot, evaluate, bench):
    module.register(app)


def main() -> None:
    app()
