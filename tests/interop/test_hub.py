"""A hub fed by two sensor processes over real zenoh: one operator, one map heading, dead-man.

Three real ``pointbot serve`` processes on loopback: two sensors replaying what each sees of the
same person (different 6-DoF poses, different body ids) and a hub fusing both. The test's own
zenoh session watches every key under ``pointbot/lab``.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("zenoh")

from app.pipeline.geometry import heading_difference_deg
from tests.conftest import REPO_ROOT
from tests.interop.support import Collector, free_port, true_heading, write_site


def _serve(*args: str) -> subprocess.Popen[bytes]:
    command = [sys.executable, "-m", "app", "serve", "--port", "0", "--no-view", *args]
    return subprocess.Popen(
        command, cwd=REPO_ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )  # fmt: skip


def test_two_sensors_one_operator_consistent_heading_and_dead_man(tmp_path: Path) -> None:
    # The gesture starts 5 s into the recordings: time for the processes to meet on zenoh.
    paths = write_site(tmp_path, start_s=5.0)
    port = free_port()
    endpoint = f"zenoh://127.0.0.1:{port}"
    hub_config = tmp_path / "hub.json"
    hub_config.write_text('{"network": {"site": "lab"}}')
    collector = Collector(port, "pointbot/lab/**")
    hub = _serve("--source", f"{endpoint}/pointbot/lab/*/frames", "--publish", endpoint,
                 "--config", str(hub_config))  # fmt: skip
    sensors = {
        name: _serve("--source", "replay", "--file", str(paths[name]),
                     "--config", str(paths[f"{name}-config"]), "--publish", endpoint)
        for name in ("a", "b")
    }  # fmt: skip
    try:
        hub_started = collector.wait(
            lambda: collector.json("/hub/events/pointing_started"), 40.0, "the hub's gesture"
        )
        for name in ("a", "b"):
            collector.wait(
                lambda n=name: collector.json(f"/{n}/events/pointing_started"), 10.0, name
            )
        time.sleep(1.0)
        hub_event = hub_started[0][1]
        headings = {
            "hub": hub_event["heading_deg"],
            "hub map": hub_event["map_heading_deg"],
            "a": collector.json("/a/events/pointing_started")[0][1]["map_heading_deg"],
            "b": collector.json("/b/events/pointing_started")[0][1]["map_heading_deg"],
        }
        truth = true_heading()
        for name, heading in headings.items():
            assert heading_difference_deg(heading, truth) < 3.0, (name, headings, truth)
        assert heading_difference_deg(headings["a"], headings["b"]) < 3.0
        # One operator across both sensors: one fused person, never a second one.
        changes = collector.json("/hub/events/operator_changed")
        assert [m["body_id"] for _, m in changes] == ["p1"]
        operator = collector.json("/hub/operator")
        assert operator[-1][1]["operator_id"] == "p1"
        assert {m["bodies"] for _, m in operator[-5:]} == {1}
        robot = collector.json("/robots/robot/cmd")
        assert robot[-1][1]["stop"] is False
        assert heading_difference_deg(robot[-1][1]["heading_deg"], truth) < 3.0

        # Sensor a stops: b still sees the person, so the gesture goes on.
        sensors["a"].send_signal(signal.SIGKILL)
        stalled = collector.wait(
            lambda: [m for _, m in collector.json("/hub/events/sensor_stalled")], 5.0, "a stalled"
        )
        assert stalled[0]["sensor_id"] == "a"
        time.sleep(1.0)
        assert collector.json("/hub/events/pointing_ended") == []

        # Sensor b stops too: the dead-man rule ends the gesture and stops the robot.
        sensors["b"].send_signal(signal.SIGKILL)
        killed = time.monotonic()
        ended = collector.wait(
            lambda: collector.json("/hub/events/pointing_ended"), 5.0, "the gesture's end"
        )
        lost = collector.wait(
            lambda: collector.json("/hub/events/tracking_lost"), 5.0, "tracking_lost"
        )
        assert ended[0][1]["reason"] == "body_lost"
        # The rules take sensor_timeout_s 0.5 + tracking_grace_s 0.2; the hub's 20 Hz tick and
        # delivery add little, the margin is for a loaded machine.
        assert ended[0][0] - killed < 2.0
        assert lost[0][0] - killed < 2.0
        assert [m["sensor_id"] for _, m in collector.json("/hub/events/sensor_stalled")] == [
            "a",
            "b",
        ]
        collector.wait(
            lambda: [
                m for t, m in collector.json("/robots/robot/cmd") if t > lost[0][0] and m["stop"]
            ],
            3.0,
            "a stop command",
        )
        state = collector.wait(
            lambda: [
                m for t, m in collector.json("/robots/robot/state")
                if t > lost[0][0] + 0.5 and m["command"] is None
            ],
            3.0,
            "the robot stopped",
        )  # fmt: skip
        assert state[-1]["robot"]["speed"] == pytest.approx(0.0, abs=1e-6)
    finally:
        for process in (*sensors.values(), hub):
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
        for process in (*sensors.values(), hub):
            try:
                process.wait(10.0)
            except subprocess.TimeoutExpired:
                process.kill()
        collector.close()
