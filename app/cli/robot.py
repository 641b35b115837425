"""``pointbot robot``: a simulated robot in its own process, driven over zenoh."""

from __future__ import annotations

import signal
import threading
from typing import Annotated

import typer
from rich.console import Console

from app.cli.options import ConfigOption, SetOption, build_config


def register(app: typer.Typer) -> None:
    """Adds this module's commands to the ``pointbot`` app."""
    app.command("robot")(robot)


def robot(
    connect: Annotated[
        str, typer.Option("--connect", help="zenoh://HOST:PORT of the pointbot that commands.")
    ],
    follow: Annotated[
        str, typer.Option("--follow", help="The commanding robot id (network.robot_id there).")
    ] = "robot",
    robot_id: Annotated[str, typer.Option("--id", help="This robot's id for its state.")] = "rover",
    timeout: Annotated[
        float, typer.Option("--timeout", help="Dead-man: stop after this long without commands.")
    ] = 0.5,
    config_file: ConfigOption = None,
    overrides: SetOption = None,
) -> None:
    """Follows the drive commands on pointbot/<site>/robots/<follow>/cmd until Ctrl-C."""
    from app.interop.endpoints import EndpointError
    from app.interop.robot_node import RobotNode

    console = Console(stderr=True)
    config = build_config(config_file, None, overrides)
    try:
        node = RobotNode(
            connect, follow=follow, robot_id=robot_id, config=config, timeout_s=timeout
        )
        node.start()
    except (EndpointError, RuntimeError) as error:
        console.print(f"[red]error:[/red] {error}")
        raise typer.Exit(code=1) from None
    stop = threading.Event()
    previous = {s: signal.signal(s, lambda *_: stop.set()) for s in (signal.SIGINT, signal.SIGTERM)}
    print(
        f"pointbot robot {robot_id}: following {node.cmd_key}, state on {node.state_key}",
        flush=True,
    )
    try:
        stop.wait()
    finally:
        node.stop()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    console.print(f"pointbot robot stopped ({node.commands} commands, {node.rejected} rejected)")
