"""``pointbot serve``: the live app (pipeline, viser 3D view, REST + WebSocket API)."""

from __future__ import annotations

import signal
import threading
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from app.cli.errors import fail, require_recording
from app.cli.options import ConfigOption, PresetOption, SetOption, build_config
from app.device.registry import resolve


def register(app: typer.Typer) -> None:
    """Adds this module's commands to the ``pointbot`` app."""
    app.command("serve")(serve)


def serve(
    source: Annotated[
        str,
        typer.Option(
            "--source",
            help="synthetic (demo: a virtual operator guides the robot until you take over), "
            "synthetic:manual, scenario:NAME, replay:FILE, ingest (POST /api/frames, "
            "WS /ws/frames), azure-kinect, webcam[:INDEX|:VIDEO], realsense[:SERIAL], "
            "zenoh://HOST:PORT/pointbot/SITE/SENSOR/frames (a wildcard * fuses several sensors: "
            "the hub).",
        ),
    ] = "synthetic",
    file: Annotated[
        Path | None,
        typer.Option(
            "--file", help="Deprecated: --source replay:FILE. A recording to replay, looped."
        ),
    ] = None,
    scenario: Annotated[
        str | None,
        typer.Option("--scenario", help="Deprecated: --source scenario:NAME."),
    ] = None,
    host: Annotated[str, typer.Option("--host", help="Interface for both servers.")] = "127.0.0.1",
    port: Annotated[
        int,
        typer.Option(
            "--port", help="REST/WebSocket API and landing page (moves to a free port if taken)."
        ),
    ] = 8000,
    viser_port: Annotated[
        int, typer.Option("--viser-port", help="3D view (viser moves to a free port if taken).")
    ] = 8080,
    config_file: ConfigOption = None,
    preset: PresetOption = None,
    overrides: SetOption = None,
    recordings: Annotated[
        Path, typer.Option("--recordings", help="Directory for recordings started in the app.")
    ] = Path("recordings"),
    publish: Annotated[
        list[str] | None,
        typer.Option(
            "--publish",
            help="Publish frames, events and state on zenoh://HOST:PORT (repeatable; adds to "
            "the config's publish list).",
        ),
    ] = None,
    view: Annotated[bool, typer.Option("--view/--no-view", help="Serve the viser 3D view.")] = True,
    token: Annotated[
        str | None,
        typer.Option(
            "--token",
            envvar="POINTBOT_TOKEN",
            help="Every API and WebSocket call must present it (Authorization: Bearer, or "
            "?token=); the 3D view then listens on 127.0.0.1 only. Generated and printed when "
            "--host is not a loopback address.",
        ),
    ] = None,
    allow_hosts: Annotated[
        list[str] | None,
        typer.Option("--allow-host", help="A further Host name the API answers to ('*': any)."),
    ] = None,
    allow_origins: Annotated[
        list[str] | None,
        typer.Option("--allow-origin", help="A web origin (http://host:port) allowed to call."),
    ] = None,
) -> None:
    """Runs the live app until Ctrl-C or SIGTERM; prints the URLs of the API and the 3D view."""
    from app.server import PortsTaken, start_server

    console = Console(stderr=True)
    argument = scenario if source == "scenario" and scenario else file
    spec = f"{source}:{argument}" if argument is not None and ":" not in source else source
    if argument is not None:
        console.print(f"note: --file/--scenario are deprecated; use --source {spec}")
    try:
        parsed = resolve(spec)
    except ValueError as error:
        raise typer.BadParameter(str(error), param_hint="--source") from None
    if parsed.name == "replay":
        require_recording(Path(str(parsed.options["path"])), "--source replay:")
    config = build_config(config_file, preset, overrides)
    try:
        server = start_server(
            config,
            spec,
            host=host,
            port=port,
            viser_port=viser_port if view else None,
            publish=publish or (),
            recordings_dir=recordings,
            token=token,
            allow_hosts=allow_hosts or (),
            allow_origins=allow_origins or (),
        )
    except PortsTaken as error:
        fail(str(error), "stop the other server, or pass --port with a free port", code=1)
    except (ImportError, ValueError, RuntimeError, OSError) as error:
        fail(f"{source} source: {error}", code=1)

    stop = threading.Event()

    def on_signal(signum: int, _frame: object) -> None:
        stop.set()

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    api_moved = f"  (port {port} was taken)" if port and server.port != port else ""
    print(f"pointbot {source}: API and landing page  {server.api_url}/{api_moved}", flush=True)
    moved = (
        f"  (port {viser_port} was taken)"
        if viser_port and server.viser_port not in (None, viser_port)
        else ""
    )
    if server.viser_url is not None:
        print(f"pointbot {source}: 3D view (viser)       {server.viser_url}{moved}", flush=True)
    print(f"pointbot {source}: API docs              {server.api_url}/docs", flush=True)
    for publisher in server.publishers:
        status = publisher.status()
        print(f"pointbot {source}: zenoh                 {status['endpoint']}", flush=True)
    if server.token is not None:
        print(f"pointbot {source}: token                 {server.token}", flush=True)
        print(f"pointbot {source}: landing page          {server.api_url}/?token={server.token}")
    print(
        "Ctrl-C stops. (This terminal stays busy: run other commands in a second one.)", flush=True
    )
    try:
        while not stop.wait(0.5):
            if not server.runtime.running:
                console.print("[red]error:[/red] the pipeline stopped")
                break
    finally:
        server.stop(timeout=1.5)
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    console.print("pointbot stopped.")
