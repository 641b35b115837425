"""``GET /api/events``: the newest events by default, the whole bounded history within reach."""

from __future__ import annotations

import socket
import tempfile

import httpx
import pytest

from app.config import PointbotConfig
from app.live.bus import EVENT_HISTORY
from app.pipeline.events import Waiting
from app.server import PortsTaken, bind_api_socket, start_server
from tests.server_support import WAIT_S


@pytest.fixture(scope="module")
def server():
    running = start_server(
        PointbotConfig(), "ingest", viser_port=None, recordings_dir=tempfile.mkdtemp()
    )
    # More events than the history keeps: the oldest fall out, ids keep increasing.
    for k in range(EVENT_HISTORY + 500):
        running.runtime.bus.publish(Waiting(t=k / 30))
    yield running
    running.stop()


@pytest.fixture(scope="module")
def client(server):
    with httpx.Client(base_url=server.api_url, timeout=WAIT_S, trust_env=False) as c:
        yield c


def test_without_since_the_newest_events_come_oldest_first(client):
    page = client.get("/api/events", params={"limit": 5}).json()
    ids = [e["id"] for e in page["events"]]
    assert ids == list(range(page["last_id"] - 4, page["last_id"] + 1))
    default = client.get("/api/events").json()["events"]
    assert len(default) == 100 and default[-1]["id"] == page["last_id"]


def test_the_whole_history_is_one_request_away(client):
    page = client.get("/api/events", params={"limit": EVENT_HISTORY}).json()
    ids = [e["id"] for e in page["events"]]
    assert len(ids) == EVENT_HISTORY
    assert ids[0] == page["oldest_id"] and ids[-1] == page["last_id"]
    assert client.get("/api/events", params={"limit": EVENT_HISTORY + 1}).status_code == 422


def test_since_pages_forward_from_an_id(client):
    oldest = client.get("/api/events", params={"limit": EVENT_HISTORY}).json()["oldest_id"]
    page = client.get("/api/events", params={"since": 0, "limit": 3}).json()
    assert [e["id"] for e in page["events"]] == [oldest, oldest + 1, oldest + 2]
    after = client.get("/api/events", params={"since": oldest + 10, "limit": 2}).json()
    assert [e["id"] for e in after["events"]] == [oldest + 11, oldest + 12]


def test_a_taken_api_port_moves_to_the_next_free_one():
    blocker = socket.socket()
    blocker.bind(("127.0.0.1", 0))
    blocker.listen()
    taken = blocker.getsockname()[1]
    try:
        try:
            moved = bind_api_socket("127.0.0.1", taken, tries=20)
        except PortsTaken:
            pytest.skip("the 19 ports after a free one are all taken on this machine")
        port = moved.getsockname()[1]
        moved.close()
        assert taken < port < taken + 20
        with pytest.raises(PortsTaken, match=rf"cannot serve the API on 127.0.0.1:{taken}"):
            bind_api_socket("127.0.0.1", taken, tries=1)
    finally:
        blocker.close()
