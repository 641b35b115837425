"""Several producers feed one server: their own clocks, their own bodies, no poisoning."""

from __future__ import annotations

import json

import pytest
from websockets.sync.client import connect

from app.config import preset_config
from app.device.frame_format import FrameFormatError
from app.device.ingest import IngestSource, Producer
from app.device.producer_clock import IDLE_FORGET_S, MAX_JUMP_S, ProducerClocks
from app.pipeline.skeleton import Frame
from app.server import start_server
from tests.server_support import WAIT_S, frame_objects, gesture


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory):
    config = preset_config("paper").patched({"source": {"stall_timeout_s": 10.0}})
    running = start_server(
        config, "ingest", viser_port=None, recordings_dir=tmp_path_factory.mktemp("r")
    )
    yield running
    running.stop()


def test_after_an_absurd_t_from_one_producer_the_others_are_accepted(client) -> None:
    poisoned = client.post("/api/frames?producer=bad", json={"t": 1e300, "bodies": []})
    assert poisoned.status_code == 422
    assert "not a usable timestamp" in poisoned.json()["detail"]["message"]
    for t in (10.0, 10.1):
        ok = client.post("/api/frames?producer=good", json={"t": t, "bodies": []})
        assert ok.status_code == 200 and ok.json() == {"accepted": 1, "t": t}
    # The producer that sent it is not poisoned either: its next sane frame counts.
    again = client.post("/api/frames?producer=bad", json={"t": 3.0, "bodies": []})
    assert again.status_code == 200
    ahead = client.post("/api/frames?producer=bad", json={"t": 3.0 + 1e6, "bodies": []})
    assert ahead.status_code == 422 and "jumps" in ahead.json()["detail"]["message"]
    assert client.post("/api/frames?producer=bad", json={"t": 3.1, "bodies": []}).is_success


def test_four_interleaved_producers_lose_nothing_and_keep_their_bodies_apart(client) -> None:
    """Each sends body "1" on its own clock (t from 0, 100, 200, 300); none is refused."""
    before = client.get("/api/health").json()["source_status"]["detail"]["accepted"]
    streams = [frame_objects(gesture(90.0 * k, t0=100.0 * k).frames[:40]) for k in range(4)]
    for i in range(40):
        for k, stream in enumerate(streams):
            response = client.post(f"/api/frames?producer=cam{k}", json=stream[i])
            assert response.status_code == 200, response.text
    health = client.get("/api/health").json()
    assert health["source_status"]["detail"]["accepted"] == before + 160
    ids = {b["id"] for b in client.get("/api/state").json()["bodies"]}
    assert {"cam0/1", "cam1/1", "cam2/1", "cam3/1"} <= ids


def test_each_websocket_connection_has_its_own_time_base(server, client) -> None:
    before = client.get("/api/health").json()["source_status"]["detail"]["accepted"]
    url = f"{server.ws_url}/ws/frames"
    with connect(url, proxy=None) as a, connect(url, proxy=None) as b:
        for k in range(30):  # both start at t = 0: they would reject each other's frames
            for socket in (a, b):
                socket.send(json.dumps({"t": k / 30, "bodies": []}))
                assert json.loads(socket.recv(timeout=WAIT_S)) == {"accepted": 1, "t": k / 30}
        a.send(json.dumps({"t": 0.5, "bodies": []}))  # back in time for a itself: refused
        assert "does not increase" in json.loads(a.recv(timeout=WAIT_S))["message"]
    detail = client.get("/api/health").json()["source_status"]["detail"]
    assert detail["accepted"] == before + 60


def test_a_bad_producer_name_is_refused(client) -> None:
    response = client.post("/api/frames?producer=../x", json={"t": 1.0, "bodies": []})
    assert response.status_code == 422 and response.json()["detail"]["error"] == "producer"


# ---- the clocks themselves (no server) --------------------------------------------------------


class Clock:
    def __init__(self) -> None:
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now


def test_the_merged_stream_increases_and_keeps_each_producers_intervals() -> None:
    clock = Clock()
    clocks = ProducerClocks(clock)
    assert clocks.map("a", 5.0, "f") == 5.0  # the first producer comes through unchanged
    clock.now += 0.5
    b0 = clocks.map("b", 1e6, "f")  # another clock entirely
    assert b0 == pytest.approx(5.5)
    clock.now += 0.1
    assert clocks.map("b", 1e6 + 0.1, "f") == pytest.approx(b0 + 0.1)
    assert clocks.map("a", 5.6, "f") == pytest.approx(5.6)
    # Out of order across producers: moved just after the previous one, and counted.
    late = clocks.map("a", 5.601, "f")
    assert late > b0 + 0.1 - 1e-9 or late == pytest.approx(5.601)
    with pytest.raises(FrameFormatError, match="jumps"):
        clocks.map("a", 5.7 + MAX_JUMP_S + 1.0, "f")
    for bad in (float("nan"), float("inf"), -1e300):
        with pytest.raises(FrameFormatError):
            clocks.map("c", bad, "f")
    assert clocks.count == 2  # the refused first frames created no producer
    clock.now += IDLE_FORGET_S + 1.0
    assert clocks.map("a", 0.0, "f") > 5.6  # forgotten, so a restarted clock is welcome


def test_named_producers_prefix_their_body_ids() -> None:
    source = IngestSource()
    obj = frame_objects(gesture(0.0).frames[:1])[0]
    sent = source.submit_obj(obj, producer=Producer.named("left"))
    assert [b.id for b in sent.bodies] == ["1"]  # the producer's view
    queued = source.read(0.1)
    assert queued is not None and [b.id for b in queued.bodies] == ["left/1"]
    source.submit_frame(Frame(7.0), producer=Producer())
    unnamed = source.read(0.1)
    assert unnamed is not None and unnamed.bodies == ()
