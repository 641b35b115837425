"""The composition root: source → recognizer → robot, viewed by viser and served by FastAPI.

Nothing here does work of its own; it builds the parts and starts and stops them in order::

    server = start_server(PointbotConfig(), "synthetic")     # free ports by default
    print(server.api_url, server.viser_url)
    ...
    server.stop()

``pointbot serve`` calls :func:`start_server` with the CLI's ports; tests and benchmarks call it
with ``port=0, viser_port=0`` (free ports) or use :func:`build_app` alone for an API without the
3D view. viser runs its own server thread on its own port (it cannot be mounted in FastAPI) and
silently moves to a free port, so the URLs printed are built from ``get_port()``.
"""

from __future__ import annotations

import contextlib
import errno
import gc
import logging
import socket
import threading
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import uvicorn
from fastapi import FastAPI

from app.access import AccessPolicy, resolve_token
from app.api import close_event_sockets, create_api
from app.config import PointbotConfig
from app.device.registry import open_source, resolve
from app.device.source import FrameSource
from app.http_server import listening_socket, uvicorn_config
from app.interop.hub import attach, is_zenoh, prepare_config
from app.live.demo import DemoSource, demo_restart_hook
from app.live.recording import RecordingManager
from app.live.robot_link import SimulationLink
from app.live.runtime import Runtime, Snapshot
from app.viser_guard import guard_viser, viser_host

log = logging.getLogger("pointbot.server")


def make_source(
    spec: str,
    config: PointbotConfig,
    robot: SimulationLink | None,
    *,
    file: str | Path | None = None,
    realtime: bool = True,
) -> tuple[str, FrameSource]:
    """``(name, source)`` for a ``--source`` value (see :mod:`app.device.registry`).

    ``synthetic`` with a robot is the demo: the virtual operator guides the robot. ``file`` is
    the older ``--source replay --file F`` (and ``--source scenario`` with a name) spelling.
    """
    if file is not None and ":" not in spec:
        spec = f"{spec}:{file}"
    parsed = resolve(spec)
    options = {**parsed.entry.serve_options, **parsed.options}
    if parsed.entry.paced:
        options["realtime"] = realtime
    sim = robot.sim if robot is not None else None
    return parsed.name, open_source(parsed.name, robot=sim, config=config, **options)


def build_app(
    config: PointbotConfig | None = None,
    source: FrameSource | str = "synthetic",
    *,
    robot: bool = True,
    file: str | Path | None = None,
    realtime: bool = True,
    recordings_dir: str | Path = "recordings",
    policy: AccessPolicy | None = None,
) -> tuple[FastAPI, Runtime]:
    """The FastAPI app and its (not yet started) runtime, for a source object or name.

    ``policy`` says who may call the API (default: loopback Host names, no token)."""
    config = config or PointbotConfig()
    if is_zenoh(source):
        config = prepare_config(config)
    link = SimulationLink(config) if robot else None
    if isinstance(source, str):
        name, source = make_source(source, config, link, file=file, realtime=realtime)
    else:
        name = source.name
    runtime = Runtime(
        config, source, link, source_name=name, recordings=RecordingManager(recordings_dir)
    )
    frame_processed = getattr(source, "frame_processed", None)
    if callable(frame_processed):  # camera sources measure capture -> event latency

        def measure_latency(snapshot: Snapshot) -> None:
            frame_processed(snapshot.frame)

        runtime.add_frame_hook(measure_latency)
    if isinstance(source, DemoSource):
        demo = source
        runtime.on_config(lambda new, _origin: demo.set_config(new))
        if demo.sim is not None:
            runtime.add_frame_hook(demo_restart_hook(runtime, demo))
    return create_api(runtime, policy=policy), runtime


@dataclass
class RunningServer:
    """Everything :func:`start_server` started; :meth:`stop` ends it all (idempotent)."""

    api: FastAPI
    runtime: Runtime
    host: str
    port: int
    viser_port: int | None
    viser: Any = None
    scene: Any = None
    token: str | None = None
    """The token every API call needs (None: none needed)."""
    viser_host: str | None = None
    _uvicorn: uvicorn.Server | None = None
    _thread: threading.Thread | None = None
    _stopped: bool = field(default=False)
    publishers: list[Any] = field(default_factory=list)

    @property
    def api_url(self) -> str:
        return f"http://{_url_host(self.host)}:{self.port}"

    @property
    def viser_url(self) -> str | None:
        if self.viser_port is None:
            return None
        return f"http://{_url_host(self.viser_host or self.host)}:{self.viser_port}"

    @property
    def ws_url(self) -> str:
        return f"ws://{_url_host(self.host)}:{self.port}"

    def stop(self, timeout: float = 2.0) -> None:
        """Stops uvicorn, the scene, viser and the pipeline, each bounded, within ``timeout``."""
        if self._stopped:
            return
        self._stopped = True
        deadline = time.monotonic() + timeout
        close_event_sockets(self.api)
        if self._uvicorn is not None:
            self._uvicorn.should_exit = True
        if self.scene is not None:
            self.scene.stop(0.5)
        self.runtime.stop(0.5)
        for publisher in self.publishers:
            publisher.close()
        self.runtime.recordings.stop()
        if self.viser is not None:
            stopper = threading.Thread(target=self.viser.stop, daemon=True)
            stopper.start()
            stopper.join(max(0.1, deadline - time.monotonic() - 0.3))
        if self._thread is not None:
            self._thread.join(max(0.1, deadline - time.monotonic()))
            if self._thread.is_alive() and self._uvicorn is not None:
                self._uvicorn.force_exit = True

    def __enter__(self) -> RunningServer:
        return self

    def __exit__(self, *_: object) -> None:
        self.stop()


def start_server(
    config: PointbotConfig | None = None,
    source: FrameSource | str = "synthetic",
    *,
    host: str = "127.0.0.1",
    port: int = 0,
    viser_port: int | None = 0,
    file: str | Path | None = None,
    robot: bool = True,
    realtime: bool = True,
    recordings_dir: str | Path = "recordings",
    publish: Sequence[str] = (),
    token: str | None = None,
    allow_hosts: Iterable[str] = (),
    allow_origins: Iterable[str] = (),
) -> RunningServer:
    """Starts the pipeline, uvicorn (REST, WebSockets, landing page) and viser (3D view).

    ``port=0`` / ``viser_port=0`` pick free ports; ``viser_port=None`` runs without the 3D view
    (API-only benchmarks). ``publish`` adds zenoh endpoints to ``config.publish``
    (docs/interop.md). Returns once both servers accept connections. A taken ``port`` moves to
    the next free one, like viser's; :class:`PortsTaken` when none of them is free.

    Access (:mod:`app.access`): only this server's Host names (and ``allow_hosts``) and its own
    origin (and ``allow_origins``); with ``token``, every API and WebSocket call must present
    it, and viser listens on loopback only. Binding a non-loopback ``host`` without a token
    generates one (``RunningServer.token``; ``pointbot serve`` prints it).
    """
    token = resolve_token(host, token)
    policy = AccessPolicy.for_server(
        host, token=token, allow_hosts=allow_hosts, allow_origins=allow_origins
    )
    api, runtime = build_app(
        config,
        source,
        robot=robot,
        file=file,
        realtime=realtime,
        recordings_dir=recordings_dir,
        policy=policy,
    )
    sock = bind_api_socket(host, port)
    bound_port = sock.getsockname()[1]
    running = RunningServer(api, runtime, host, bound_port, None, token=policy.token)
    try:
        if viser_port is not None:
            import viser

            from app.scene.view import SceneView

            running.viser_host = viser_host(host, policy)
            running.viser = viser.ViserServer(
                host=running.viser_host, port=viser_port, verbose=False
            )
            running.viser_port = running.viser.get_port()
            guard_viser(running.viser, policy)
            running.scene = SceneView(running.viser, runtime)
            api.state.scene_stats = running.scene.stats
        api.state.viser_url = running.viser_url
        api.state.api_url = running.api_url
        running.publishers = attach(runtime, runtime.source, [*runtime.config.publish, *publish])
        api.state.publishers = running.publishers
        runtime.start()
        if running.scene is not None:
            running.scene.start()
        server = uvicorn.Server(uvicorn_config(api))
        running._uvicorn = server
        running._thread = threading.Thread(
            target=server.run, kwargs={"sockets": [sock]}, name="pointbot-uvicorn", daemon=True
        )
        running._thread.start()
        deadline = time.monotonic() + 10.0
        while not server.started:
            if not running._thread.is_alive() or time.monotonic() > deadline:
                raise RuntimeError("uvicorn did not start")
            time.sleep(0.01)
    except BaseException:
        running.stop()
        with contextlib.suppress(OSError):
            sock.close()
        raise
    # What exists now (the app, viser, the models, imported modules) lives as long as the
    # server: moving it out of the collector's reach keeps full collections, which otherwise
    # pause every thread for tens of ms on this heap, short (the ingest latency's p99).
    gc.freeze()
    return running


#: How many ports after the requested one the API tries, as viser does for the 3D view.
PORT_TRIES = 20


class PortsTaken(OSError):
    """Neither the requested API port nor the next :data:`PORT_TRIES` - 1 could be bound."""


def bind_api_socket(host: str, port: int, tries: int = PORT_TRIES) -> socket.socket:
    """A socket bound to ``port`` or, when that is taken, the next free one (``0``: any free).

    A second ``pointbot serve`` thus starts beside the first instead of failing, as viser does
    for its own port; the CLI prints the port it got.
    """
    candidates = [0] if port == 0 else range(port, min(port + tries, 65536))
    last: OSError | None = None
    for candidate in candidates:
        try:
            sock = listening_socket(host, candidate)  # TCP_NODELAY on accepted connections
        except OSError as error:
            last = error
            if error.errno not in (errno.EADDRINUSE, errno.EACCES):
                break  # e.g. an address not on this machine: the next port will not help
            continue
        try:
            sock.listen(2048)  # a port can be bound (SO_REUSEADDR) yet already listened on
        except OSError as error:
            sock.close()
            last = error
            continue
        return sock
    span = f"{port}" if port == 0 or tries == 1 else f"{port}-{port + tries - 1}"
    reason = last.strerror if last is not None and last.strerror else str(last)
    raise PortsTaken(f"cannot serve the API on {host}:{span}: {reason}")


def _url_host(host: str) -> str:
    if host in ("0.0.0.0", "::", ""):
        return "127.0.0.1" if host != "::" else "[::1]"
    return f"[{host}]" if ":" in host else host
