"""The dead-man rule on a real server: a producer that goes silent mid-gesture stops the robot.

Also the recognizer's side of it: tracks are bounded, and a stall drops every track.
"""

from __future__ import annotations

import json
import time

import httpx
import numpy as np
import pytest
from websockets.sync.client import connect

from app.config import preset_config
from app.pipeline.recognizer import Recognizer
from app.pipeline.skeleton import NUM_JOINTS, Body, Frame
from app.server import start_server
from tests.server_support import WAIT_S, EventSocket, frame_objects, gesture

STALL_S = 0.5


@pytest.fixture
def server(tmp_path):
    config = preset_config("paper").patched({"source": {"stall_timeout_s": STALL_S}})
    running = start_server(config, "ingest", viser_port=None, recordings_dir=tmp_path)
    yield running
    running.stop()


def test_a_producer_that_stops_mid_gesture_ends_it_and_stops_the_robot(server) -> None:
    g = gesture(90.0, t0=0.0)
    # Up to the middle of the hold: the gesture has started, the arm is still up.
    middle = (g.truth.expected_detection_t() + g.truth.t_lower) / 2
    hold_end = next(i for i, f in enumerate(g.frames) if f.t >= middle)
    objects = frame_objects(g.frames[:hold_end])  # raised and held: then silence
    with (
        httpx.Client(base_url=server.api_url, trust_env=False, timeout=WAIT_S) as client,
        EventSocket(f"{server.ws_url}/ws/events") as events,
        connect(f"{server.ws_url}/ws/frames?ack=none", proxy=None) as producer,
    ):
        for obj in objects:
            producer.send(json.dumps(obj))
            time.sleep(1 / 120)  # faster than real time, but no stall between frames
        last_frame_wall = time.time()
        started = events.wait_for(lambda e: e["type"] == "pointing_started")
        robot = client.get("/api/robot").json()
        assert robot["command"] is not None  # the robot follows the gesture
        ended = events.wait_for(lambda e: e["type"] == "pointing_ended")
        lost = events.wait_for(lambda e: e["type"] == "tracking_lost")
        # (the socket is still open: silence, not a hang-up, triggers the rule)
        health = client.get("/api/health").json()
        robot = client.get("/api/robot").json()
    with httpx.Client(base_url=server.api_url, trust_env=False, timeout=WAIT_S) as client:
        assert started["body_id"] == ended["body_id"] == lost["body_id"] == "1"
        assert ended["reason"] == "source_stalled" and lost["reason"] == "source_stalled"
        assert ended["id"] < lost["id"]
        assert robot["command"] is None  # stopped
        assert health["source_stalled"] is True and health["status"] == "degraded"
        assert health["stalls"] == 1
        # acted on within the timeout of the last frame (the server's own measure) ...
        assert 0.8 * STALL_S <= health["last_stall_s"] <= STALL_S
        # ... and seen by a client soon after (bus time vs. this process's send time)
        assert lost["wall_time"] - last_frame_wall < STALL_S + 0.5
        print(
            f"stall acted {health['last_stall_s']:.3f} s after the last frame; tracking_lost "
            f"published {lost['wall_time'] - last_frame_wall:.3f} s after the client's last send"
        )
        assert client.get("/api/state").json()["bodies"] == []
        # Frames again: the stall is over, but nobody steers until a new gesture is held.
        t = g.frames[hold_end].t
        response = client.post(
            "/api/frames",
            json={"t": t + 5.0, "bodies": []},
            headers={"content-type": "application/json"},
        )
        assert response.status_code == 200
        deadline = time.monotonic() + WAIT_S
        while client.get("/api/health").json()["source_stalled"]:
            assert time.monotonic() < deadline
            time.sleep(0.02)
        assert client.get("/api/state").json()["operator_id"] is None


def test_the_watchdog_fires_once_per_silence(server) -> None:
    with httpx.Client(base_url=server.api_url, trust_env=False, timeout=WAIT_S) as client:
        post = {"headers": {"content-type": "application/json"}}
        assert client.post("/api/frames", json={"t": 1.0, "bodies": []}, **post).is_success
        deadline = time.monotonic() + WAIT_S
        while not client.get("/api/health").json()["source_stalled"]:
            assert time.monotonic() < deadline
            time.sleep(0.02)
        time.sleep(3 * STALL_S)
        assert client.get("/api/health").json()["stalls"] == 1
        assert client.post("/api/frames", json={"t": 2.0, "bodies": []}, **post).is_success
        while client.get("/api/health").json()["stalls"] < 2:
            assert time.monotonic() < deadline
            time.sleep(0.02)


def _body(body_id: str, x: float) -> Body:
    joints = np.zeros((NUM_JOINTS, 3))
    joints[:, 0] = x
    joints[:, 2] = 2.0
    return Body(body_id, joints, np.full(NUM_JOINTS, 2, dtype=np.int8))


def test_tracks_are_bounded_the_longest_unseen_first() -> None:
    config = preset_config("paper").patched({"source": {"max_tracks": 8}})
    recognizer = Recognizer(config)
    for k in range(100):  # a broken producer: a new body id every frame
        recognizer.process(Frame(k / 30, (_body(f"id{k}", 0.0), _body("steady", 1.0))))
        assert recognizer.track_count <= 8
    ids = {b.id for b in recognizer.state().bodies}
    assert "steady" in ids and "id99" in ids and "id0" not in ids


def test_a_stall_drops_every_track_and_the_operator() -> None:
    recognizer = Recognizer(preset_config("paper"))
    g = gesture(0.0)
    events = [e for f in g.frames[: len(g.frames) // 2] for e in recognizer.process(f)]
    assert any(e["type"] == "pointing_started" for e in events)
    stalled = recognizer.source_stalled()
    assert [e["type"] for e in stalled] == ["pointing_ended", "tracking_lost", "operator_changed"]
    assert stalled[0]["reason"] == stalled[1]["reason"] == "source_stalled"
    assert recognizer.track_count == 0 and recognizer.operator_id is None
    assert recognizer.source_stalled() == []  # nothing left to end
