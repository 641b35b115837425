"""Ingest over a real uvicorn on loopback: good frames make events, bad ones 422/413, counted."""

from __future__ import annotations

import json
import math
import time

import httpx
import pytest
from websockets.sync.client import connect

from app.config import preset_config
from app.server import start_server
from tests.server_support import WAIT_S, EventSocket, frame_objects, gesture


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory):
    """The paper preset (no filter), so detection times are exact frame times."""
    # The dead-man rule would end the gesture between tests; these build on one gesture.
    config = preset_config("paper").patched({"source": {"stall_timeout_s": 10.0}})
    running = start_server(
        config,
        "ingest",
        viser_port=None,
        recordings_dir=tmp_path_factory.mktemp("recordings"),
    )
    yield running
    running.stop()


@pytest.fixture(scope="module")
def first_gesture(server, client):
    """One gesture at 45° posted as a JSON array, seen on /ws/events; later tests build on it."""
    g = gesture(45.0, t0=0.0)
    with EventSocket(f"{server.ws_url}/ws/events") as events:
        response = client.post("/api/frames", json=frame_objects(g.frames))
        assert response.status_code == 200, response.text
        assert response.json() == {"accepted": len(g.frames), "t": g.frames[-1].t}
        started = events.wait_for(lambda e: e["type"] == "pointing_started")
        ended = events.wait_for(lambda e: e["type"] == "pointing_ended")
    return g, started, ended


def test_a_gesture_posted_as_frames_is_detected_at_the_exact_frame(first_gesture):
    g, started, ended = first_gesture
    assert started["body_id"] == "1"
    assert started["arm"] == "right"
    assert started["compass"] == "NE"
    assert started["heading_deg"] == pytest.approx(45.0, abs=0.5)
    # The hand enters the 13 cm band, the pose is held 1 s: the first frame after that fires.
    assert started["t"] == pytest.approx(g.truth.expected_detection_t(1.0), abs=1e-9)
    assert started["detection_s"] == pytest.approx(1.0, abs=1 / 30 + 1e-9)
    assert ended["t"] > started["t"]
    assert ended["id"] > started["id"]


def test_events_endpoint_pages_through_the_history_with_increasing_ids(first_gesture, client):
    _, started, _ = first_gesture
    page = client.get("/api/events", params={"since": 0, "limit": 1000}).json()
    ids = [e["id"] for e in page["events"]]
    assert ids == sorted(ids) and len(set(ids)) == len(ids)
    assert page["last_id"] == ids[-1]
    assert started["id"] in ids
    after = client.get("/api/events", params={"since": started["id"], "limit": 2}).json()
    assert [e["id"] for e in after["events"]] == [started["id"] + 1, started["id"] + 2][
        : len(after["events"])
    ]
    assert all(e["id"] > started["id"] for e in after["events"])
    bad = client.get("/api/events", params={"limit": 0})
    assert bad.status_code == 422


def test_ws_events_replays_history_since_an_id(first_gesture, server):
    _, started, _ = first_gesture
    with EventSocket(f"{server.ws_url}/ws/events?since={started['id'] - 1}") as events:
        replayed = events.wait_for(lambda e: e["id"] == started["id"])
    assert replayed["type"] == "pointing_started"
    assert replayed["heading_deg"] == started["heading_deg"]


def test_state_shows_the_body_with_filtered_joints_and_phase(first_gesture, client):
    g, _, _ = first_gesture
    state = client.get("/api/state").json()
    assert state["t"] == pytest.approx(g.frames[-1].t)
    assert state["operator_id"] == "1"
    (body,) = state["bodies"]
    assert body["id"] == "1" and body["is_operator"] and body["rejected"] is None
    assert body["phase"] == "idle"  # the arm is down again after the gesture
    head = body["joints"]["Head"]
    expected = g.frames[-1].bodies[0].joint("Head").tolist()
    assert head == pytest.approx(expected, abs=1e-9)  # paper preset: no filter
    assert set(body["joints"]) >= {"SpineBase", "HandRight", "ThumbRight"}


def _bad_frame(t: float) -> dict:
    obj = frame_objects(gesture(0.0, t0=t).frames[:1])[0]
    obj["bodies"][0]["joints"]["HandRight"] = [0.1, float("nan"), 2.0]
    return obj


@pytest.mark.parametrize(
    ("body", "content_type", "status", "kind", "says"),
    [
        (b'{"t": 1.0, "bodies": [', "application/json", 422, "frame_format", "malformed JSON"),
        (b'{"bodies": []}', "application/json", 422, "frame_format", "'t' must be a number"),
        (
            b'{"t": 99.0, "bodies": [{"id": "1"}]}',
            "application/json",
            422,
            "frame_format",
            "bodies[0]: 'joints' must be an object",
        ),
        (
            b'{"t": 99.0, "bodies": [{"id": "1", "joints": {"Nose": [0, 0, 1]}}]}',
            "application/json",
            422,
            "frame_format",
            "unknown joint 'Nose'",
        ),
        (
            b'{"t": 99.0, "bodies": [{"id": "1", "joints": {"Head": [0, 700, 2000]}}]}',
            "application/json",
            422,
            "frame_format",
            "wrong units?",
        ),
        (b"", "application/json", 422, "frame_format", "empty body"),
        (b"[1, 2]", "application/json", 422, "frame_format", "frames[0]: a frame must be"),
    ],
)
def test_bad_frames_are_refused_with_what_and_where(
    first_gesture, client, body, content_type, status, kind, says
):
    before = client.get("/api/health").json()["input_errors"]["total"]
    response = client.post("/api/frames", content=body, headers={"content-type": content_type})
    assert response.status_code == status, response.text
    detail = response.json()["detail"]
    assert detail["error"] == kind
    assert says in detail["message"]
    refused = detail.get("rejected", 1)  # a batch counts each refused frame
    assert client.get("/api/health").json()["input_errors"]["total"] == before + refused


def test_a_nan_joint_is_refused_and_nothing_else_is_disturbed(first_gesture, client, server):
    g, _, _ = first_gesture
    before = client.get("/api/state").json()
    health = client.get("/api/health").json()
    t = g.t_next + 1.0
    # Python's json would write NaN; the API must catch it wherever it is.
    body = json.dumps(_bad_frame(t))
    assert "NaN" in body
    response = client.post("/api/frames", content=body)
    assert response.status_code == 422
    detail = response.json()["detail"]
    assert detail["where"] == "frame: bodies[0]"
    assert "joint 'HandRight' has a non-finite coordinate" in detail["message"]
    after = client.get("/api/state").json()
    assert after["t"] == before["t"] and after["operator_id"] == before["operator_id"]
    later = client.get("/api/health").json()
    assert later["input_errors"]["counts"]["frame_format"] == (
        health["input_errors"]["counts"].get("frame_format", 0) + 1
    )
    assert later["loop_errors"] == 0 and later["running"]
    # The stream goes on: the next good frame is accepted and processed.
    good = frame_objects(gesture(0.0, t0=t).frames[:1])[0]
    assert client.post("/api/frames", json=good).json()["accepted"] == 1
    server_state = _wait_state_t(client, t)
    assert server_state["operator_id"] == "1"


def _wait_accepted(client: httpx.Client, accepted: int) -> dict:
    """Health once the ingest source accepted ``accepted`` frames and the pipeline read them."""
    deadline = time.monotonic() + WAIT_S
    while time.monotonic() < deadline:
        health = client.get("/api/health").json()
        detail = health["source_status"]["detail"]
        if detail["accepted"] >= accepted and detail["queued"] == 0:
            return health
        time.sleep(0.02)
    raise AssertionError(f"the ingest source never accepted {accepted} frames")


def _wait_frames(client: httpx.Client, frames: int) -> dict:
    """Health once the pipeline has processed ``frames`` frames in all."""
    deadline = time.monotonic() + WAIT_S
    while time.monotonic() < deadline:
        health = client.get("/api/health").json()
        if health["frames"] >= frames:
            return health
        time.sleep(0.02)
    raise AssertionError(f"the pipeline never reached {frames} frames")


def _wait_state_t(client: httpx.Client, t: float) -> dict:
    deadline = time.monotonic() + WAIT_S
    while time.monotonic() < deadline:
        state = client.get("/api/state").json()
        if state["t"] is not None and math.isclose(state["t"], t):
            return state
        time.sleep(0.02)
    raise AssertionError(f"state never reached t={t}")


def test_time_going_backwards_is_refused(first_gesture, client):
    response = client.post("/api/frames", json={"t": 0.5, "bodies": []})
    assert response.status_code == 422
    assert "does not increase" in response.json()["detail"]["message"]


def test_oversized_bodies_get_413(first_gesture, client):
    big = b"[" + b" " * (5 * 1024 * 1024) + b"]"
    response = client.post("/api/frames", content=big)
    assert response.status_code == 413
    assert "over the limit" in response.json()["detail"]["message"]
    assert client.get("/api/health").json()["input_errors"]["counts"]["too_large"] >= 1


def test_json_lines_bodies_name_the_bad_line(first_gesture, client):
    state = client.get("/api/state").json()
    t = state["t"] + 10.0
    lines = [json.dumps({"t": t, "bodies": []}), "{nope", json.dumps({"t": t + 1, "bodies": []})]
    response = client.post(
        "/api/frames",
        content="\n".join(lines).encode(),
        headers={"content-type": "application/x-ndjson"},
    )
    assert response.status_code == 422
    detail = response.json()["detail"]
    assert detail["message"].startswith("line 2: malformed JSON")
    # Each line is judged on its own: the good ones around the bad one went in.
    assert (detail["accepted"], detail["rejected"]) == (2, 1)
    assert detail["t"] == t + 1
    _wait_state_t(client, t + 1)


def test_a_batch_with_a_header_and_bad_frames_reports_each(first_gesture, client):
    t = client.get("/api/state").json()["t"] + 10.0
    mm = {"t": t, "bodies": [{"id": "7", "joints": {"Head": [0.0, 700.0, 2000.0]}}]}
    lines = [
        json.dumps({"format": "pointbot-frames", "version": 1, "units": "mm"}),
        json.dumps(mm),
        json.dumps({"t": t + 1, "bodies": [{"id": "7", "joints": {"Nose": [0, 0, 1]}}]}),
        json.dumps({"t": t - 0.5, "bodies": []}),
        json.dumps({"t": t + 2, "bodies": [{"id": 7, "joints": {"Head": [1, 2]}}]}),
    ]
    response = client.post(
        "/api/frames", content="\n".join(lines), headers={"content-type": "application/x-ndjson"}
    )
    assert response.status_code == 422
    detail = response.json()["detail"]
    assert (detail["accepted"], detail["rejected"]) == (1, 3)
    assert detail["errors"][0].startswith("line 3: bodies[0]: unknown joint 'Nose'")
    assert "line 4: t=" in detail["errors"][1] and "does not increase" in detail["errors"][1]
    assert detail["errors"][2].startswith("line 5: bodies[0]: joint 'Head' must be [x, y, z]")
    # The header's millimetres were converted: the head is 0.7 m up, 2 m out.
    state = _wait_state_t(client, t)
    head = next(b for b in state["bodies"] if b["id"] == "7")["joints"]["Head"]
    assert head == pytest.approx([0.0, 0.7, 2.0])


def test_ws_frames_replies_to_each_message_and_survives_bad_ones(first_gesture, server, client):
    t = client.get("/api/state").json()["t"] + 20.0
    with connect(f"{server.ws_url}/ws/frames", proxy=None, open_timeout=WAIT_S) as socket:
        socket.send(json.dumps({"t": t, "bodies": []}))
        assert json.loads(socket.recv(timeout=WAIT_S)) == {"accepted": 1, "t": t}
        socket.send("not json")
        reply = json.loads(socket.recv(timeout=WAIT_S))
        assert reply["error"] == "frame_format" and "malformed JSON" in reply["message"]
        socket.send(json.dumps({"t": t + 1, "bodies": [{"id": "9", "joints": {"Head": [1]}}]}))
        reply = json.loads(socket.recv(timeout=WAIT_S))
        assert reply["where"] == "frame: bodies[0]"
        assert "joint 'Head' must be [x, y, z] numbers" in reply["message"]
        socket.send(json.dumps({"t": t + 2, "bodies": []}))
        assert json.loads(socket.recv(timeout=WAIT_S)) == {"accepted": 1, "t": t + 2}


def test_health_reports_the_source_and_counters(first_gesture, client):
    health = client.get("/api/health").json()
    assert health["status"] == "ok" and health["running"]
    assert health["source"] == "ingest"
    assert health["source_status"]["name"] == "ingest"
    assert health["frames"] >= len(first_gesture[0].frames)
    assert health["last_event_id"] >= first_gesture[1]["id"]
    assert health["viser_url"] is None and health["scene"] is None


def test_a_producer_that_never_reads_replies_is_not_stalled(first_gesture, server, client):
    """``pointbot send`` style: frames fired over /ws/frames, replies never read."""
    before = client.get("/api/health").json()["source_status"]["detail"]["accepted"]
    t0 = client.get("/api/state").json()["t"] + 100.0
    count = 3000
    url = f"{server.ws_url}/ws/frames?ack=none"
    with connect(url, proxy=None, open_timeout=WAIT_S) as socket:
        for i in range(count):
            socket.send(json.dumps({"t": t0 + i / 30, "bodies": []}))
        # (a connection is a producer with its own time base: its t is not the stream's)
        _wait_accepted(client, before + count)
    health = client.get("/api/health").json()
    assert health["source_status"]["detail"]["accepted"] == before + count
    assert health["loop_errors"] == 0


def test_ws_frames_can_reply_to_errors_only(first_gesture, server, client):
    t0 = client.get("/api/state").json()["t"] + 1000.0
    frames = client.get("/api/health").json()["frames"]
    url = f"{server.ws_url}/ws/frames?ack=errors"
    with connect(url, proxy=None, open_timeout=WAIT_S) as socket:
        socket.send(json.dumps({"t": t0, "bodies": []}))
        socket.send(json.dumps({"t": t0 - 1, "bodies": []}))
        socket.send(json.dumps({"t": t0 + 1, "bodies": []}))
        reply = json.loads(socket.recv(timeout=WAIT_S))
        assert reply["error"] == "frame_format" and "does not increase" in reply["message"]
        with pytest.raises(TimeoutError):
            socket.recv(timeout=0.5)  # the good frames got no reply
    _wait_frames(client, frames + 2)


def test_event_sockets_that_hang_up_are_unsubscribed_at_once(first_gesture, server):
    bus = server.runtime.bus
    before = bus.subscriber_count
    sockets = [EventSocket(f"{server.ws_url}/ws/events") for _ in range(3)]
    deadline = time.monotonic() + WAIT_S
    while bus.subscriber_count < before + 3:
        assert time.monotonic() < deadline
        time.sleep(0.01)
    for s in sockets:
        s.close()
    # No event is published meanwhile: the server notices the hang-ups by itself.
    while bus.subscriber_count > before:
        assert time.monotonic() < deadline, "closed sockets stayed subscribed"
        time.sleep(0.01)


def test_ws_frames_refuses_an_oversized_message_and_stays_open(first_gesture, server, client):
    before = client.get("/api/health").json()["input_errors"]["counts"].get("too_large", 0)
    t = client.get("/api/state").json()["t"] + 2000.0
    url = f"{server.ws_url}/ws/frames"
    with connect(url, proxy=None, open_timeout=WAIT_S, max_size=None) as socket:
        socket.send("[" + " " * (5 * 1024 * 1024) + "]")
        reply = json.loads(socket.recv(timeout=WAIT_S))
        assert reply["error"] == "too_large" and "over the limit" in reply["message"]
        socket.send(json.dumps({"t": t, "bodies": []}))
        assert json.loads(socket.recv(timeout=WAIT_S)) == {"accepted": 1, "t": t}
    after = client.get("/api/health").json()["input_errors"]["counts"]["too_large"]
    assert after == before + 1
