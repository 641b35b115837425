"""A robot in its own zenoh session follows drive commands and stops when they cease."""

from __future__ import annotations

import json
import time

import pytest

pytest.importorskip("zenoh")

from app.config import PointbotConfig
from app.interop.robot_node import RobotNode
from tests.interop.support import Collector, free_port


def test_robot_node_follows_commands_rejects_bad_ones_and_stops_on_silence() -> None:
    port = free_port()
    commander = Collector(port, "pointbot/lab/robots/rover1/state", mode="listen")
    config = PointbotConfig().patched({"network": {"site": "lab"}})
    node = RobotNode(f"zenoh://127.0.0.1:{port}", follow="robot", robot_id="rover1",
                     config=config, timeout_s=0.5)  # fmt: skip
    node.start()
    publisher = commander.session.declare_publisher("pointbot/lab/robots/robot/cmd")
    try:
        commander.wait(lambda: commander.json("/rover1/state"), 10.0, "the robot's state")
        drive = {"robot_id": "robot", "t": 1.0, "stop": False, "heading_deg": 90.0, "speed": 3.0}
        for _ in range(15):
            publisher.put(json.dumps(drive))
            time.sleep(0.1)
        state = commander.json("/rover1/state")[-1][1]
        assert state["command"] == {"heading_deg": 90.0, "speed": 3.0}
        assert state["robot"]["speed"] > 0.0
        for bad in (b"{not json", b'{"stop": false, "heading_deg": 90}',
                    b'{"stop": false, "heading_deg": 90, "speed": 1e9}', b"[]"):  # fmt: skip
            publisher.put(bad)
        publisher.put(json.dumps(drive))
        commander.wait(lambda: node.rejected == 4, 3.0, "four rejected commands")
        assert node.state()["command"] == {"heading_deg": 90.0, "speed": 3.0}
        silent = time.monotonic()
        stopped = commander.wait(
            lambda: [(t, m) for t, m in commander.json("/rover1/state")
                     if t > silent and m["command"] is None],
            3.0,
            "the dead-man stop",
        )  # fmt: skip
        assert stopped[0][0] - silent < 0.5 + 0.3
        assert stopped[0][1]["deadman_stops"] == 1
    finally:
        publisher.undeclare()
        node.stop()
        commander.close()
