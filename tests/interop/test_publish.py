"""A publishing server on a real zenoh session: its frames, events and ROS messages arrive."""

from __future__ import annotations

import json
import urllib.request
from pathlib import Path

import pytest

pytest.importorskip("zenoh")

from mcap_ros2._dynamic import generate_dynamic

from app.device.registry import open_source
from app.interop.ros import MARKER, MARKER_DEF, POSE_STAMPED, POSE_STAMPED_DEF
from app.pipeline.geometry import heading_difference_deg
from app.server import start_server
from tests.interop.support import (
    TARGET,
    Collector,
    free_port,
    sensor_config,
    true_heading,
    write_site,
)


def test_events_frames_and_ros_messages_arrive_at_a_subscriber(tmp_path: Path) -> None:
    paths = write_site(tmp_path, seconds=20.0)
    port = free_port()
    collector = Collector(port, "pointbot/lab/**", mode="listen")
    source = open_source("replay", path=paths["a"], realtime=True, loop=True)
    # The endpoint from the config's publish list (serve --publish adds to it).
    config = sensor_config("a").patched({"publish": [f"zenoh://127.0.0.1:{port}"]})
    server = start_server(config, source, viser_port=None)
    try:
        started = collector.wait(
            lambda: collector.json("/a/events/pointing_started"), 15.0, "pointing_started"
        )
        event = started[0][1]
        assert event["sensor_id"] == "a"
        assert event["type"] == "pointing_started"
        assert isinstance(event["id"], int)
        # The map-frame fields: the ray from sensor a's pose meets the floor at the target.
        assert heading_difference_deg(event["map_heading_deg"], true_heading()) < 1.5
        assert event["map_floor_hit"][:2] == pytest.approx(list(TARGET), abs=0.05)
        frames = collector.json("/a/frames")
        assert len(frames) >= 30
        envelope = frames[-1][1]
        assert envelope["sensor"]["id"] == "a"
        assert envelope["sensor"]["yaw_deg"] == 20.0
        assert envelope["frame"]["bodies"][0]["id"] == "11"
        seqs = [f[1]["seq"] for f in frames]
        assert seqs == sorted(seqs) and len(set(seqs)) == len(seqs)
        operator = collector.json("/a/operator")
        assert any(m["operator_id"] == "11" for _, m in operator)
        # ROS 2 messages, CDR: decoded with mcap-ros2-support's decoder.
        target = collector.wait(lambda: collector.raw("/a/pointing/target"), 5.0, "target")
        pose = generate_dynamic(POSE_STAMPED, POSE_STAMPED_DEF)[POSE_STAMPED](target[0])
        assert pose.header.frame_id == "map"
        assert [pose.pose.position.x, pose.pose.position.y] == pytest.approx(list(TARGET), abs=0.05)
        ray = collector.raw("/a/pointing/ray")
        marker = generate_dynamic(MARKER, MARKER_DEF)[MARKER](ray[0])
        assert marker.type == 0 and len(marker.points) == 2
        assert marker.points[0].z == pytest.approx(event["map_ray"]["origin"][2], abs=1e-3)
        robot = collector.wait(lambda: collector.json("/robots/robot/state"), 5.0, "robot state")
        assert robot[-1][1]["robot_id"] == "robot"
        publisher = server.publishers[0].status()
        assert publisher["errors"] == 0 and publisher["sent"]["events"] >= 2
        with urllib.request.urlopen(f"{server.api_url}/api/health", timeout=5) as response:
            health = json.load(response)
        assert health["zenoh"][0]["endpoint"] == f"zenoh://127.0.0.1:{port}?connect"
        assert health["zenoh"][0]["keys"]["frames"] == "pointbot/lab/a/frames"
        assert health["zenoh"][0]["sent"]["frames"] >= 30
    finally:
        server.stop()
        collector.close()
