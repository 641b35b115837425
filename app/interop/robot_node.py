"""A robot as a separate process: it follows the drive commands a pointbot publishes on zenoh.

``pointbot robot --connect zenoh://HOST:PORT --follow robot --id rover1`` subscribes to
``pointbot/<site>/robots/<follow>/cmd`` (what the hub's robot is told to do, sent at
``network.state_rate_hz``), drives its own simulated robot with it and publishes its state on
``pointbot/<site>/robots/<id>/state``. Several robots may follow one commander.

The command stream is a control surface, so the node trusts nothing: a message that is not a
valid command is counted and ignored, a ``stop`` stops at once, and a dead-man timer stops the
robot when no valid command came for ``timeout_s`` (a crashed hub, a cut link).
"""

from __future__ import annotations

import logging
import math
import threading
import time
from typing import Any

import orjson

from app.config import PointbotConfig
from app.interop import keys
from app.interop.endpoints import SESSIONS, parse_endpoint
from app.robot_sim.map import load_map
from app.robot_sim.simulation import Simulation

log = logging.getLogger("pointbot.robot")

STEP_HZ = 30.0


class RobotNode:
    """Subscribes to commands, steps a simulated robot in real time, publishes its state."""

    def __init__(
        self,
        url: str,
        *,
        follow: str = "robot",
        robot_id: str = "rover",
        config: PointbotConfig | None = None,
        timeout_s: float = 0.5,
    ) -> None:
        self.config = config or PointbotConfig()
        site = self.config.network.site
        self.endpoint = parse_endpoint(url, default_mode="connect")
        self.robot_id = robot_id
        self.timeout_s = timeout_s
        self.sim = Simulation(load_map(), self.config)
        self.cmd_key = keys.robot_key(site, follow, "cmd")
        self.state_key = keys.robot_key(site, robot_id, "state")
        self.commands = 0
        self.rejected = 0
        self.last_error: str | None = None
        self.deadman_stops = 0
        self._last_command: float | None = None
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._session: Any = None

    def start(self) -> None:
        self._session = SESSIONS.acquire(self.endpoint, self.config.network.multicast_scouting)
        self._subscriber = self._session.declare_subscriber(self.cmd_key, self._on_command)
        self._publisher = self._session.declare_publisher(self.state_key)
        self._thread = threading.Thread(target=self._run, name="pointbot-robot", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(2.0)
        if self._session is not None:
            self._subscriber.undeclare()
            self._publisher.undeclare()
            SESSIONS.release(self._session)
            self._session = None

    def _on_command(self, sample: Any) -> None:
        try:
            message = orjson.loads(sample.payload.to_bytes())
            if not isinstance(message, dict) or not isinstance(message.get("stop"), bool):
                raise ValueError("a command is an object with a boolean 'stop'")
            heading, speed = _number(message.get("heading_deg")), _number(message.get("speed"))
            if not message["stop"]:
                if heading is None or speed is None:
                    raise ValueError("a drive command needs finite heading_deg and speed")
                if not 0 <= speed <= self.config.robot.max_speed:
                    raise ValueError(f"speed {speed} outside 0..{self.config.robot.max_speed}")
        except (ValueError, orjson.JSONDecodeError) as error:
            self.rejected += 1
            self.last_error = f"{sample.key_expr}: {error}"[:300]
            return
        with self._lock:
            self._last_command = time.monotonic()
            self.commands += 1
            if message["stop"]:
                self.sim.stop()
            elif heading is not None and speed is not None:
                self.sim.command(heading, speed)

    def _run(self) -> None:
        period = 1.0 / STEP_HZ
        next_step = time.monotonic()
        while not self._stop.is_set():
            next_step += period
            with self._lock:
                now = time.monotonic()
                stale = self._last_command is not None and now - self._last_command > self.timeout_s
                if stale and self.sim.state(trail=False)["command"] is not None:
                    self.sim.stop()  # dead-man: the commander went silent
                    self.deadman_stops += 1
                self.sim.step(period)
                state = self.state()
            try:
                self._publisher.put(orjson.dumps(state))
            except Exception as error:  # the network must not stop the robot's own loop
                self.last_error = str(error)
            self._stop.wait(max(0.0, next_step - time.monotonic()))

    def state(self) -> dict[str, Any]:
        snapshot = self.sim.state(trail=False)
        return {
            "robot_id": self.robot_id,
            "t": snapshot["t"],
            "robot": snapshot["robot"],
            "command": snapshot["command"],
            "commands": self.commands,
            "rejected": self.rejected,
            "deadman_stops": self.deadman_stops,
        }


def _number(value: Any) -> float | None:
    """A finite number from JSON (not a bool), or None."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value) if math.isfinite(value) else None
