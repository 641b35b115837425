"""How pointbot's uvicorn listens: a TCP socket that sends at once, and bounded waits.

* **TCP_NODELAY.** asyncio disables Nagle's algorithm only on sockets whose protocol number is
  ``IPPROTO_TCP``; a listening socket made with ``socket.socket(AF_INET, SOCK_STREAM)`` has
  protocol 0, and so had every connection accepted from it. uvicorn writes a response's headers
  and body separately, so each keep-alive response then waited for the client's delayed ACK
  (40 ms on Linux). :func:`listening_socket` makes the socket with ``IPPROTO_TCP`` and sets
  ``TCP_NODELAY`` on it, which accepted sockets inherit.
* **Header timeout.** uvicorn bounds the idle time between keep-alive requests
  (``timeout_keep_alive``) but not the time a client takes to send its request headers: a
  client that connects and trickles (or sends nothing) holds a connection for ever.
  :class:`HeaderTimeoutH11Protocol` closes a connection whose request headers are not complete
  :data:`HEADER_TIMEOUT_S` after its first byte (or after it opened).
"""

from __future__ import annotations

import asyncio
import logging
import socket
from typing import Any

import uvicorn
from uvicorn.protocols.http.h11_impl import H11Protocol

log = logging.getLogger("pointbot.http")

#: A request's headers must be complete this long after the connection opened or its first byte.
HEADER_TIMEOUT_S = 10.0
#: An idle keep-alive connection is closed after this long.
KEEP_ALIVE_S = 5
#: A WebSocket peer that answers no ping for this long is dropped. Generous: a producer's pong
#: waits behind its unread frames when the server falls behind, which is backlog, not death
#: (a silent producer is the dead-man rule's business, within a second).
WS_PING_INTERVAL_S = 20.0
WS_PING_TIMEOUT_S = 60.0
#: The largest WebSocket message uvicorn reads (the ingest limit is checked again, with a reply).
WS_MAX_BYTES = 8 * 1024 * 1024


def listening_socket(host: str, port: int) -> socket.socket:
    """A bound TCP socket (not listening yet) whose accepted connections have TCP_NODELAY."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        sock.bind((host, port))
    except OSError:
        sock.close()
        raise
    return sock


class HeaderTimeoutH11Protocol(H11Protocol):
    """uvicorn's h11 protocol with a deadline for each request's headers."""

    header_timeout_s = HEADER_TIMEOUT_S
    timed_out = 0
    """Connections closed for slow headers (all servers in this process)."""

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        self._header_timer: asyncio.TimerHandle | None = None
        super().connection_made(transport)
        self._arm()

    def data_received(self, data: bytes) -> None:
        before = self.cycle
        if before is None or before.response_complete:
            self._arm()  # a new request begins: its headers have the deadline
        super().data_received(data)
        if self.cycle is not before:  # its headers are in
            self._disarm()

    def connection_lost(self, exc: Exception | None) -> None:
        self._disarm()
        super().connection_lost(exc)

    def _arm(self) -> None:
        if self._header_timer is None:
            self._header_timer = self.loop.call_later(self.header_timeout_s, self._headers_late)

    def _disarm(self) -> None:
        if self._header_timer is not None:
            self._header_timer.cancel()
            self._header_timer = None

    def _headers_late(self) -> None:
        self._header_timer = None
        transport = self.transport
        if transport.is_closing() or transport.get_protocol() is not self:
            return  # closed already, or upgraded to a WebSocket
        if self.cycle is not None and not self.cycle.response_complete:
            return  # a request is being served
        HeaderTimeoutH11Protocol.timed_out += 1
        log.info(
            "closing a connection whose request headers took over %.0f s", self.header_timeout_s
        )
        transport.close()


def uvicorn_config(app: Any) -> uvicorn.Config:
    """uvicorn's settings for pointbot (one place, so tests and benchmarks serve the same)."""
    return uvicorn.Config(
        app,
        log_level="warning",
        lifespan="off",
        http=HeaderTimeoutH11Protocol,
        timeout_keep_alive=KEEP_ALIVE_S,
        timeout_graceful_shutdown=1,
        ws_max_size=WS_MAX_BYTES,
        ws_ping_interval=WS_PING_INTERVAL_S,
        ws_ping_timeout=WS_PING_TIMEOUT_S,
    )
