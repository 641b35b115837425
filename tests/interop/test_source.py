"""The zenoh source on a real session: bad messages are counted and named, good ones fused."""

from __future__ import annotations

import json
import time

import pytest

pytest.importorskip("zenoh")

from app.config import PointbotConfig
from app.device.frame_format import frame_to_obj
from app.interop import keys
from app.interop.endpoints import EndpointError, ZenohEndpoint, parse_endpoint, session_config
from app.interop.source import ZenohFrameSource
from app.interop.synthetic_site import SitePerson, sensor_view
from app.pipeline.map_frame import SensorPose
from tests.interop.support import free_port


def test_endpoint_grammar() -> None:
    e = parse_endpoint("zenoh://127.0.0.1:7447/pointbot/lab/*/frames", "listen")
    assert (e.host, e.port, e.key, e.mode) == ("127.0.0.1", 7447, "pointbot/lab/*/frames", "listen")
    assert e.locator == "tcp/127.0.0.1:7447"
    assert parse_endpoint("zenoh://127.0.0.1:7447?listen", "connect").mode == "listen"
    for bad, problem in [
        ("tcp/127.0.0.1:7447", "starts with zenoh://"),
        ("zenoh://127.0.0.1", "HOST:PORT"),
        ("zenoh://127.0.0.1:7447?router", "unknown option"),
        ("zenoh://127.0.0.1:99999", "bad port"),
    ]:
        with pytest.raises(EndpointError, match=problem):
            parse_endpoint(bad, "connect")


def test_bad_messages_are_counted_and_good_frames_fused() -> None:
    import zenoh

    port = free_port()
    config = PointbotConfig().patched({"network": {"site": "lab"}})
    source = ZenohFrameSource(f"zenoh://127.0.0.1:{port}/pointbot/lab/*/frames", config)
    source.start()
    sender = zenoh.open(session_config(ZenohEndpoint("127.0.0.1", port, "", "connect")))
    try:
        pose = SensorPose.from_config(config.sensor)
        frame = sensor_view(pose, [SitePerson("p", 1.0, -2.0)], 0.5, ["3"])
        good = keys.frame_envelope(config.sensor, 1, frame_to_obj(frame))
        bad_sensor = {**good, "sensor": {"id": "a b", "position_m": [0, 0, 1]}}
        bad_frame = {
            **good,
            "frame": {"t": 1.0, "bodies": [{"id": "1", "joints": {"Nose": [0, 0, 1]}}]},
        }
        key = keys.frames_key("lab", "front")
        deadline = time.monotonic() + 10.0
        while source.status().errors == 0 and time.monotonic() < deadline:
            sender.put(key, b"{not json")  # until the peers have met
            time.sleep(0.1)
            source.read(0.05)
        for payload in (json.dumps(bad_sensor), json.dumps(bad_frame), b"[1, 2]"):
            sender.put(key, payload)
        sender.put(key, json.dumps(good))
        fused = None
        while time.monotonic() < deadline:
            out = source.read(0.1)
            if out is not None and out.bodies:
                fused = out
                break
        assert fused is not None
        assert [b.id for b in fused.bodies] == ["p1"]
        # Back in the level frame: the body stands where the map says.
        assert fused.bodies[0].joints[0] == pytest.approx(
            pose.to_level(frame.bodies[0].joints)[0], abs=1e-9
        )
        status = source.status()
        assert status.errors >= 4
        assert "pointbot/lab/front/frames" in (status.last_error or "")
        assert status.detail["sensors"]["sensor"]["frames"] == 1
    finally:
        sender.close()
        source.stop()
