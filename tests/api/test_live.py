"""The live demo's API on a real uvicorn: the synthetic source, config, robot, recordings."""

from __future__ import annotations

import json
import time
from pathlib import Path

import jsonschema
import pytest

from app.config import PointbotConfig
from app.device.frame_format import read_frames
from app.server import start_server
from tests.server_support import WAIT_S, EventSocket


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory):
    running = start_server(
        PointbotConfig(),
        "synthetic",
        viser_port=None,
        recordings_dir=tmp_path_factory.mktemp("recordings"),
    )
    yield running
    running.stop()


def test_a_gesture_of_the_synthetic_person_yields_pointing_started_on_the_socket(server):
    source = server.runtime.source
    source.set_mode("manual")  # the virtual operator stops guiding the robot
    with EventSocket(f"{server.ws_url}/ws/events") as events:
        source.set_heading(270.0)
        source.set_arm("left")
        source.point()
        started = events.wait_for(
            lambda e: e["type"] == "pointing_started" and e.get("compass") == "W"
        )
    assert started["arm"] == "left"
    # Sensor noise is on (Kinect-like jitter): the heading is close, not exact.
    assert started["heading_deg"] == pytest.approx(270.0, abs=8.0)
    assert started["detection_s"] >= 1.0


def test_held_pointing_follows_the_heading_slider_and_steers_the_robot(server, client):
    source = server.runtime.source
    # Steering by pointing_updated is a robot option (off: the paper's robot).
    client.patch("/api/config", json={"robot": {"follow_updates": True}})
    client.post("/api/robot/reset")
    with EventSocket(f"{server.ws_url}/ws/events") as events:
        source.set_arm("auto")
        source.set_heading(0.0)
        source.hold(True)
        events.wait_for(lambda e: e["type"] == "pointing_started" and e["compass"] == "N")
        source.set_heading(45.0)
        updated = events.wait_for(
            lambda e: e["type"] == "pointing_updated" and 40.0 < e["heading_deg"] < 60.0
        )
        source.hold(False)
        ended = events.wait_for(lambda e: e["type"] == "pointing_ended")
    assert updated["compass"] == "NE" and updated["arm"] == "right"
    assert ended["t"] > updated["t"]
    robot = client.get("/api/robot").json()
    assert robot["metrics"]["gestures"] >= 1 and robot["metrics"]["commands"] >= 2


def test_config_round_trip_reaches_the_recognizer(server, client):
    config = client.get("/api/config").json()
    assert config == server.runtime.config.model_dump()
    assert PointbotConfig.model_validate(config).detection.hold_s == 1.0
    response = client.patch("/api/config", json={"detection": {"hold_s": 0.6}})
    assert response.status_code == 200
    assert response.json()["detection"]["hold_s"] == 0.6
    assert client.get("/api/config").json()["detection"]["hold_s"] == 0.6
    assert server.runtime.config.detection.hold_s == 0.6
    # The loop applies it before its next frame.
    deadline = time.monotonic() + WAIT_S
    while server.runtime._recognizer.config.detection.hold_s != 0.6:
        assert time.monotonic() < deadline, "the recognizer never got the new config"
        time.sleep(0.01)


def test_config_change_is_an_event(server, client):
    with EventSocket(f"{server.ws_url}/ws/events") as events:
        client.patch("/api/config", json={"speed": {"v_max": 6.5}})
        event = events.wait_for(lambda e: e["type"] == "config_changed")
    assert event["origin"] == "api"
    assert event["patch"] == {"speed": {"v_max": 6.5}}


def test_presets_apply_and_manual_changes_make_the_config_custom(client):
    paper = client.patch("/api/config", json={"preset": "paper"}).json()
    assert paper["preset"] == "paper"
    assert paper["filter"]["enabled"] is False
    assert paper["detection"]["require_extension"] is False
    custom = client.patch("/api/config", json={"filter": {"enabled": True}}).json()
    assert custom["preset"] == "custom"
    robust = client.patch("/api/config", json={"preset": "robust"}).json()
    assert robust["preset"] == "robust" and robust["filter"]["enabled"] is True
    # A change that presets do not govern keeps the preset's name.
    assert (
        client.patch("/api/config", json={"detection": {"tolerance_m": 0.15}}).json()["preset"]
        == "robust"
    )


@pytest.mark.parametrize(
    ("body", "field", "says"),
    [
        ({"detection": {"hold_s": 99}}, "detection.hold_s", "less than or equal to 10"),
        ({"detection": {"tolerance_m": "wide"}}, "detection.tolerance_m", "valid number"),
        ({"detection": {"holdtime": 1}}, "detection.holdtime", "Extra inputs"),
        ({"speed": {"h_min_m": 0.7}}, "speed", "h_min_m must be below h_max_m"),
        ({"robot": {"controller": "magic"}}, "robot.controller", "open-loop"),
        ({"preset": "fast"}, "preset", "robust"),
    ],
)
def test_config_validation_names_the_field(client, body, field, says):
    before = client.get("/api/config").json()
    errors_before = client.get("/api/health").json()["input_errors"]["counts"].get("config", 0)
    response = client.patch("/api/config", json=body)
    assert response.status_code == 422, response.text
    detail = response.json()["detail"]
    assert detail["error"] == "config"
    assert any(e["field"] == field for e in detail["errors"]), detail
    assert says in detail["message"]
    assert client.get("/api/config").json() == before
    health = client.get("/api/health").json()
    assert health["input_errors"]["counts"]["config"] == errors_before + 1


@pytest.mark.parametrize(
    ("raw", "says"),
    [
        (b'{"detection": {"hold_s": NaN}}', "NaN is not valid JSON"),
        (b'{"detection": {"hold_s": 1.0', "malformed JSON"),
        (b"[1, 2]", "must be a JSON object"),
    ],
)
def test_malformed_config_bodies_are_refused(client, raw, says):
    response = client.patch("/api/config", content=raw)
    assert response.status_code == 422
    assert says in response.json()["detail"]["message"]


def test_oversized_config_gets_413(client):
    response = client.patch("/api/config", content=b"{" + b" " * 70_000 + b"}")
    assert response.status_code == 413


def test_posting_frames_to_a_synthetic_source_is_a_conflict(client):
    response = client.post("/api/frames", json={"t": 1.0, "bodies": []})
    assert response.status_code == 409
    assert "--source ingest" in response.json()["detail"]["message"]


def test_robot_state_reset_and_pause(server, client):
    robot = client.get("/api/robot").json()
    assert robot["map"] == "hotel-hallway"
    assert robot["map_info"]["corners"] == 10
    assert robot["map_info"]["path_length"] == pytest.approx(187.0)
    assert set(robot["metrics"]) >= {"gestures", "wall_hits", "completion_time_s", "avg_speed"}
    paused = client.post("/api/robot/pause", params={"paused": True}).json()
    assert paused == {"paused": True}
    deadline = time.monotonic() + WAIT_S
    while not client.get("/api/robot").json()["paused"]:
        assert time.monotonic() < deadline
        time.sleep(0.02)
    reset = client.post("/api/robot/reset").json()
    assert reset["robot"]["x"] == robot["map_info"]["start"][0]
    assert reset["robot"]["y"] == robot["map_info"]["start"][1]
    assert reset["metrics"]["gestures"] == 0 and reset["trail"] == [robot["map_info"]["start"]]
    # Paused: the robot stays at the start however long the stream runs.
    time.sleep(0.3)
    state = client.get("/api/robot").json()
    assert (state["robot"]["x"], state["robot"]["y"]) == tuple(robot["map_info"]["start"])
    client.post("/api/robot/pause", params={"paused": False})
    kinds = [e["type"] for e in client.get("/api/events", params={"limit": 1000}).json()["events"]]
    assert "robot_paused" in kinds and "robot_reset" in kinds


def test_recording_start_stop_list_and_replay(server, client):
    assert client.get("/api/recordings/status").json()["recording"] is False
    started = client.post("/api/recordings/start", params={"name": "demo-1"}).json()
    assert started["recording"] is True and started["path"].endswith("demo-1.jsonl")
    deadline = time.monotonic() + WAIT_S
    while client.get("/api/recordings/status").json()["frames"] < 10:
        assert time.monotonic() < deadline
        time.sleep(0.02)
    stopped = client.post("/api/recordings/stop").json()
    assert stopped["recording"] is False and stopped["frames"] >= 10
    listing = client.get("/api/recordings").json()
    assert [r["name"] for r in listing] == ["demo-1.jsonl"]
    frames = list(read_frames(started["path"]))
    assert len(frames) == stopped["frames"]
    assert all(b.id == "operator" for f in frames for b in f.bodies if not b.id.startswith("p"))
    again = client.post("/api/recordings/start", params={"name": "demo-1"})
    assert again.status_code == 422 and "exists already" in again.json()["detail"]["message"]
    bad = client.post("/api/recordings/start", params={"name": "../evil"})
    assert bad.status_code == 422 and "no paths" in bad.json()["detail"]["message"]


def test_landing_page_and_openapi(client):
    page = client.get("/")
    assert page.status_code == 200 and "pointbot" in page.text and "/ws/events" in page.text
    assert client.get("/static/app.js").status_code == 200
    schema = client.get("/openapi.json").json()
    paths = set(schema["paths"])
    assert {
        "/api/health",
        "/api/state",
        "/api/events",
        "/api/config",
        "/api/frames",
        "/api/robot",
        "/api/robot/reset",
        "/api/recordings",
        "/api/recordings/start",
        "/api/recordings/stop",
    } <= paths
    docs = client.get("/docs")
    assert docs.status_code == 200
    # Swagger UI comes from this server, not a CDN, so /docs works offline.
    assert "/static-offline-docs/swagger-ui-bundle.js" in docs.text and "cdn" not in docs.text
    bundle = client.get("/static-offline-docs/swagger-ui-bundle.js")
    assert bundle.status_code == 200 and len(bundle.content) > 100_000
    info = client.get("/api/info").json()
    assert info["source"] == "synthetic" and info["viser_url"] is None


def test_event_schema_is_served_and_every_event_sent_matches_it(server, client):
    schema = client.get("/api/schema/events").json()
    kinds = {ref["$ref"].rsplit("/", 1)[-1] for ref in schema["oneOf"]}
    assert {"PointingStarted", "PointingEnded", "WallHit", "ConfigChanged"} <= kinds
    started = schema["$defs"]["PointingStarted"]
    assert started["properties"]["type"]["const"] == "pointing_started"
    assert {"type", "t", "body_id", "heading_deg", "speed"} <= set(started["required"])
    assert "elevation_deg" not in started["required"]
    source = server.runtime.source
    source.set_mode("manual")
    with EventSocket(f"{server.ws_url}/ws/events") as socket:
        source.set_heading(90.0)
        source.point()
        socket.wait_for(lambda e: e["type"] == "pointing_ended")
    client.patch("/api/config", json={"detection": {"hold_s": 0.9}})
    events = client.get("/api/events", params={"limit": 1000}).json()["events"]
    assert {"config_changed", "pointing_started", "pointing_ended"} <= {e["type"] for e in events}
    validator = jsonschema.Draft202012Validator(schema)
    for event in events:
        validator.validate(event)
    with pytest.raises(jsonschema.ValidationError):
        validator.validate({"type": "pointing_started", "t": 1.0})  # no body, no heading


def test_the_documented_event_schema_is_the_served_one(client):
    text = (Path(__file__).resolve().parents[2] / "docs" / "events.md").read_text(encoding="utf-8")
    documented = json.loads(text.split("```json\n", 1)[1].split("```", 1)[0])
    assert documented == client.get("/api/schema/events").json()
