"""Input that once gave 500s or stalled the server: now 4xx, counted, and health stays fast."""

from __future__ import annotations

import json
import threading
import time

import httpx
import numpy as np
import pytest
from websockets.sync.client import connect

from app.api.ingest_parsing import MAX_BODY_FRAMES
from app.config import PointbotConfig
from app.device.json_limits import MAX_DEPTH, nesting_depth_exceeds
from app.server import start_server
from tests.server_support import JSON_HEADERS, WAIT_S

BOMB = "[" * 100_000 + "]" * 100_000
SMALL_BOMB = "[" * 10_000 + "]" * 10_000  # (a config patch may have 64 kB)


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory):
    running = start_server(
        PointbotConfig(), "ingest", viser_port=None, recordings_dir=tmp_path_factory.mktemp("r")
    )
    yield running
    running.stop()


@pytest.mark.parametrize(
    "body",
    [
        SMALL_BOMB,
        '{"preset": ' + SMALL_BOMB + "}",
        '{"detection": {"hold_s": ' + "[" * 40 + "]" * 40 + "}}",
    ],
    ids=["bare", "in-preset", "40-deep"],
)
def test_nesting_bombs_in_a_config_patch_give_422(client, body) -> None:
    response = client.patch("/api/config", content=body)
    assert response.status_code == 422
    assert "nested more than" in response.json()["detail"]["message"]


@pytest.mark.parametrize("content_type", ["application/json", "application/x-ndjson"])
def test_nesting_bombs_in_frames_give_422(client, content_type) -> None:
    before = client.get("/api/health").json()["input_errors"]["total"]
    response = client.post("/api/frames", content=BOMB, headers={"content-type": content_type})
    assert response.status_code == 422
    assert "nested more than" in json.dumps(response.json())
    assert client.get("/api/health").json()["input_errors"]["total"] == before + 1


def test_a_nesting_bomb_over_the_websocket_is_answered_and_counted(server, client) -> None:
    before = client.get("/api/health").json()["input_errors"]["total"]
    with connect(f"{server.ws_url}/ws/frames", proxy=None, max_size=None) as socket:
        socket.send(BOMB)
        reply = json.loads(socket.recv(timeout=WAIT_S))
        assert reply["error"] == "frame_format" and "nested more than" in reply["message"]
        socket.send(json.dumps({"t": 1.0, "bodies": []}))  # the socket stays open
        assert json.loads(socket.recv(timeout=WAIT_S)) == {"accepted": 1, "t": 1.0}
    assert client.get("/api/health").json()["input_errors"]["total"] == before + 1


@pytest.mark.parametrize(
    ("patch", "field"),
    [
        ({"preset": ["x"]}, "preset"),
        ({"preset": {"a": 1}}, "preset"),
        ({"detection": {"hold_s": "1.5"}}, "detection.hold_s"),
        ({"filter": {"enabled": "yes"}}, "filter.enabled"),
        ({"filter": {"enabled": 1}}, "filter.enabled"),
        ({"source": {"max_tracks": 2.5}}, "source.max_tracks"),
        ({"source": {"stall_timeout_s": 0}}, "source.stall_timeout_s"),
    ],
)
def test_wrong_types_are_422_not_coerced(client, patch, field) -> None:
    before = client.get("/api/config").json()
    response = client.patch("/api/config", json=patch)
    assert response.status_code == 422, response.text
    assert field in [e["field"] for e in response.json()["detail"]["errors"]]
    assert client.get("/api/config").json() == before


def test_an_int_still_counts_as_a_float(client) -> None:
    response = client.patch("/api/config", json={"detection": {"hold_s": 1}})
    assert response.status_code == 200 and response.json()["detection"]["hold_s"] == 1.0


def _lines(count: int, t0: float) -> bytes:
    """JSON Lines of small one-body frames (8 joints each), about 380 bytes a frame."""
    names = ["Head", "Neck", "SpineBase", "SpineMid", "ShoulderLeft", "ShoulderRight"]
    names += ["HandLeft", "HandRight"]
    body = {"id": "b" * 40, "joints": {n: [0.1, 0.2 + i / 10, 2.0] for i, n in enumerate(names)}}
    rows = [json.dumps({"t": t0 + k / 1000, "bodies": [body]}) for k in range(count)]
    return ("\n".join(rows) + "\n").encode()


@pytest.mark.parametrize("encoding", ["lines", "array"])
def test_the_frame_cap_holds_for_every_encoding(client, encoding) -> None:
    before = client.get("/api/health").json()["source_status"]["detail"]["accepted"]
    frames = [{"t": 100.0 + k, "bodies": []} for k in range(MAX_BODY_FRAMES + 1)]
    if encoding == "lines":
        body = "\n".join(json.dumps(f) for f in frames).encode()
        headers = {"content-type": "application/x-ndjson"}
    else:
        body, headers = json.dumps(frames).encode(), JSON_HEADERS
    response = client.post("/api/frames", content=body, headers=headers)
    assert response.status_code == 413
    assert f"over the limit of {MAX_BODY_FRAMES}" in response.json()["detail"]["message"]
    assert client.get("/api/health").json()["source_status"]["detail"]["accepted"] == before


def test_a_3_mb_body_does_not_hold_up_health(server, client) -> None:
    """The body is parsed in the worker thread; health keeps answering under 100 ms.

    (Parsing on the event loop held every request up for 1-1.8 s.) The machine these tests
    run on is shared: a measurement whose worst call was pre-empted is taken again, up to three
    times; a blocked event loop fails every one of them.
    """
    worst = []
    for attempt in range(3):
        latencies = _health_during_a_big_body(server, client, producer=f"big{attempt}")
        worst.append(max(latencies))
        print(
            f"health during a 3 MB body: median {np.median(latencies):.1f} ms, "
            f"max {max(latencies):.1f} ms ({len(latencies)} calls)"
        )
        if worst[-1] < 100:
            break
    assert min(worst) < 100, f"health took up to {worst} ms"


def _health_during_a_big_body(server, client, producer: str) -> list[float]:
    body = _lines(MAX_BODY_FRAMES, t0=10_000.0)
    assert 3_000_000 < len(body) < 4_000_000
    latencies: list[float] = []
    done = threading.Event()
    replies: list[int] = []

    def post() -> None:
        headers = {"content-type": "application/x-ndjson"}
        with httpx.Client(base_url=server.api_url, timeout=WAIT_S, trust_env=False) as other:
            url = f"/api/frames?producer={producer}"
            replies.append(other.post(url, content=body, headers=headers).status_code)
        done.set()

    poster = threading.Thread(target=post)
    client.get("/api/health")  # the connection is open before the body goes
    poster.start()
    busy_seen = False
    while not done.is_set():
        started = time.perf_counter()
        health = client.get("/api/health").json()
        latencies.append((time.perf_counter() - started) * 1000)
        busy_seen |= health["ingest_pending"] > 0
        time.sleep(0.005)
    poster.join()
    assert replies == [200]
    assert busy_seen and len(latencies) >= 10  # health was asked while the body was parsed
    return latencies


def test_the_depth_scan_ignores_brackets_in_strings() -> None:
    assert not nesting_depth_exceeds(json.dumps(["[" * 100, "{" * 100]).encode())
    assert not nesting_depth_exceeds(json.dumps(['\\"[[[[[' * 50]).encode())
    deep = "[" * (MAX_DEPTH + 1) + "]" * (MAX_DEPTH + 1)
    assert nesting_depth_exceeds(deep.encode())
    assert not nesting_depth_exceeds(("[" * MAX_DEPTH + "]" * MAX_DEPTH).encode())
