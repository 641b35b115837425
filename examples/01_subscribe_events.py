"""Subscribe to a running server's events over its WebSocket.

    pointbot serve &                                          # the demo: a virtual operator
    python examples/01_subscribe_events.py --url ws://127.0.0.1:8000/ws/events

Without ``--url`` it starts its own server on a free loopback port (the demo, no 3D view) and
listens to that. Each message is one event's JSON (see ``GET /api/schema/events``) with the
bus's ``id`` and ``wall_time``.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import time
from collections.abc import Iterator

from websockets.sync.client import connect

from app.config import PointbotConfig


@contextlib.contextmanager
def events_url(url: str | None) -> Iterator[str]:
    """``url``, or the URL of a server started here (stopped on exit)."""
    if url is not None:
        yield url
        return
    from app.server import start_server

    with start_server(PointbotConfig(), "synthetic", viser_port=None) as server:
        yield f"{server.ws_url}/ws/events"


def main() -> None:
    parser = argparse.ArgumentParser(description="Print a pointbot server's events.")
    parser.add_argument("--url", help="ws://HOST:PORT/ws/events (default: start a server)")
    parser.add_argument("--count", type=int, default=3, help="pointing_started events to wait for")
    parser.add_argument("--seconds", type=float, default=60.0, help="give up after this long")
    args = parser.parse_args()

    seen = 0
    deadline = time.monotonic() + args.seconds
    with events_url(args.url) as url, connect(url, proxy=None) as socket:
        while seen < args.count and time.monotonic() < deadline:
            try:
                event = json.loads(socket.recv(timeout=max(0.01, deadline - time.monotonic())))
            except TimeoutError:
                break
            if event["type"] in ("pointing_started", "pointing_ended"):
                extra = event.get("reason") or f"{event['compass']} at {event['speed']:.2f} px/s"
                print(f"#{event['id']:<5} t={event['t']:7.2f}  {event['type']:<16} {extra}")
                seen += event["type"] == "pointing_started"
            elif event["type"] in ("wall_hit", "goal_reached", "operator_changed"):
                print(f"#{event['id']:<5} t={event['t']:7.2f}  {event['type']}")
    print(f"{seen} gestures seen")


if __name__ == "__main__":
    main()
