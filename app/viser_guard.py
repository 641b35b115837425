"""The Host and Origin rules of :mod:`app.access` on viser's own port.

viser runs its own websockets server in its own thread; it cannot sit behind pointbot's ASGI
middleware, and it has no hook for checking a handshake. Its server object (a
``websockets.asyncio.server.Server``) does call ``process_request`` for every request, HTTP and
WebSocket alike, so :func:`guard_viser` wraps that: a request whose ``Host`` is not this server's,
or that carries a foreign ``Origin``, gets 403 with the reason before viser sees it. Without it,
any page the operator visits could open the scene's WebSocket and move the sliders.

viser has no means of checking a token. When a token is in force, pointbot therefore binds viser
to 127.0.0.1 whatever ``--host`` says (see :func:`viser_host`): the 3D view is for the machine
the server runs on (use an SSH tunnel to watch from elsewhere), while the token guards the API.
"""

from __future__ import annotations

import gc
import http
import time
from typing import Any

from websockets.asyncio.server import Server, ServerConnection
from websockets.http11 import Request, Response

from app.access import AccessPolicy


def viser_host(host: str, policy: AccessPolicy) -> str:
    """Where viser listens: ``host``, or loopback when a token is in force."""
    return "127.0.0.1" if policy.token is not None else host


def guard_viser(viser_server: Any, policy: AccessPolicy, timeout: float = 5.0) -> None:
    """Makes the running ``viser.ViserServer`` refuse foreign Hosts and Origins.

    Raises RuntimeError if viser's websockets server cannot be found (a viser version whose
    internals differ): pointbot then does not serve the 3D view unguarded.
    """
    port = viser_server.get_port()
    deadline = time.monotonic() + timeout
    while True:
        server = _find_server(port)
        if server is not None:
            break
        if time.monotonic() > deadline:
            raise RuntimeError(f"cannot guard viser on port {port}: its server was not found")
        time.sleep(0.02)
    original = server.process_request

    async def process_request(connection: ServerConnection, request: Request) -> Response | None:
        host = request.headers.get("Host")
        reason = policy.host_problem(host) or policy.origin_problem(
            request.headers.get("Origin"), host
        )
        if reason is not None:
            return connection.respond(http.HTTPStatus.FORBIDDEN, reason + "\n")
        if original is None:
            return None
        response = original(connection, request)
        if hasattr(response, "__await__"):
            response = await response  # type: ignore[misc]
        return response  # type: ignore[return-value]

    server.process_request = process_request


def _find_server(port: int) -> Server | None:
    for obj in gc.get_objects():
        if isinstance(obj, Server):
            try:
                sockets = obj.sockets
            except Exception:
                continue
            if any(s.getsockname()[1] == port for s in sockets):
                return obj
    return None
