"""Back-to-back keep-alive requests: what TCP_NODELAY on the accepted sockets is worth.

One uvicorn serves the same app on two listening sockets at once: one made as pointbot made it
before (``socket.socket(AF_INET, SOCK_STREAM)``: protocol 0, so asyncio never set TCP_NODELAY on
the connections it accepted) and one from :func:`app.http_server.listening_socket`. A client
sends ``GET /api/health`` on one keep-alive connection, waits for the whole response, and sends the
next, on each socket in turn, so both figures come from the same run on the same machine.
"""

from __future__ import annotations

import socket
import statistics
import tempfile
import threading
import time
from typing import Any

import uvicorn

from app.config import PointbotConfig
from app.http_server import listening_socket, uvicorn_config
from app.server import build_app

REQUESTS = 60
WARMUP = 5


def _old_style_socket() -> socket.socket:
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.bind(("127.0.0.1", 0))
    return sock


def _round_trips(port: int, count: int) -> list[float]:
    """Milliseconds per request, back to back on one connection."""
    request = f"GET /api/health HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n\r\n".encode()
    times = []
    with socket.create_connection(("127.0.0.1", port), timeout=10.0) as client:
        client.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)  # (the client is not tested)
        for _ in range(count):
            started = time.perf_counter()
            client.sendall(request)
            data = b""
            while b"\r\n\r\n" not in data:
                data += client.recv(65536)
            head, _, body = data.partition(b"\r\n\r\n")
            length = next(
                int(line.split(b":", 1)[1])
                for line in head.split(b"\r\n")
                if line.lower().startswith(b"content-length:")
            )
            while len(body) < length:
                body += client.recv(65536)
            times.append((time.perf_counter() - started) * 1000.0)
    return times


def bench_keepalive() -> dict[str, Any]:
    api, runtime = build_app(
        PointbotConfig(), "ingest", robot=False, recordings_dir=tempfile.gettempdir()
    )
    before, after = _old_style_socket(), listening_socket("127.0.0.1", 0)
    server = uvicorn.Server(uvicorn_config(api))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [before, after]}, daemon=True)
    runtime.start()
    thread.start()
    try:
        deadline = time.monotonic() + 10
        while not server.started and time.monotonic() < deadline:
            time.sleep(0.01)
        results = {}
        for name, sock in (("without_nodelay", before), ("with_nodelay", after)):
            times = _round_trips(sock.getsockname()[1], REQUESTS + WARMUP)[WARMUP:]
            results[name] = {
                "median_ms": round(statistics.median(times), 2),
                "max_ms": round(max(times), 2),
                "requests": len(times),
            }
        results["speedup"] = round(
            results["without_nodelay"]["median_ms"] / results["with_nodelay"]["median_ms"], 1
        )
        return results
    finally:
        server.should_exit = True
        thread.join(5)
        runtime.stop()
