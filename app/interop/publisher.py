"""Publishing a running pointbot on zenoh: frames, events, operator state, robot state, commands.

The publisher hangs off the runtime without changing it: it subscribes to the event bus and adds
a frame hook, so every message is sent from the pipeline thread right after the frame that
caused it (zenoh's ``put`` does not block on slow subscribers). Key expressions and envelopes:
:mod:`app.interop.keys`. A failing put is counted and logged, never raised into the pipeline.
"""

from __future__ import annotations

import logging
import threading
import time
from typing import Any

import orjson

from app.config import PointbotConfig
from app.device.frame_format import frame_to_obj
from app.interop import keys
from app.interop.endpoints import SESSIONS, parse_endpoint
from app.interop.ros import PointingMessages
from app.live.bus import EventRecord
from app.live.runtime import Runtime, Snapshot
from app.robot_sim.state import RobotState

log = logging.getLogger("pointbot.interop")

#: The operator state is re-sent at least this often (s) even when nothing changed.
OPERATOR_HEARTBEAT_S = 1.0


def _json(value: Any) -> bytes:
    return orjson.dumps(value, option=orjson.OPT_SERIALIZE_NUMPY)


class ZenohPublisher:
    """Publishes one runtime on one zenoh endpoint; :meth:`close` undeclares everything."""

    def __init__(self, runtime: Runtime, url: str, *, publish_frames: bool = True) -> None:
        config = runtime.config
        self.endpoint = parse_endpoint(url, default_mode="connect")
        self.runtime = runtime
        self.publish_frames = publish_frames
        self._session = SESSIONS.acquire(self.endpoint, config.network.multicast_scouting)
        self._lock = threading.Lock()
        self._closed = False
        self._seq = 0
        self._last_operator: tuple[Any, Any] | None = None
        self._operator_sent = 0.0
        self._state_sent = 0.0
        self._ros = PointingMessages()
        self.sent: dict[str, int] = {"frames": 0, "events": 0, "operator": 0, "robot": 0}
        self.errors = 0
        self.last_error: str | None = None
        self._bind(config)
        self._unsubscribe = runtime.bus.subscribe(self._on_event)
        runtime.add_frame_hook(self._on_frame)
        runtime.on_config(lambda new, _origin: self._bind(new))

    def _bind(self, config: PointbotConfig) -> None:
        """(Re)declares the publishers for the config's site, sensor and robot ids."""
        with self._lock:
            self._config = config
            site, sensor, robot = config.network.site, config.sensor.id, config.network.robot_id
            self._keys = {
                "frames": keys.frames_key(site, sensor),
                "operator": keys.sensor_key(site, sensor, "operator"),
                "robot": keys.robot_key(site, robot, "state"),
                "cmd": keys.robot_key(site, robot, "cmd"),
                "target": keys.sensor_key(site, sensor, "pointing/target"),
                "ray": keys.sensor_key(site, sensor, "pointing/ray"),
            }
            old = getattr(self, "_publishers", {})
            for publisher in old.values():
                self._safely(publisher.undeclare)
            self._publishers = {
                name: self._session.declare_publisher(key)
                for name, key in self._keys.items()
                if name in ("frames", "operator", "robot", "cmd")
            }

    # ---- what is sent ------------------------------------------------------------------------

    def _on_frame(self, snapshot: Snapshot) -> None:
        if self._closed or snapshot.frame is None:
            return
        config = snapshot.config
        now = time.monotonic()
        if self.publish_frames:
            self._seq += 1
            envelope = keys.frame_envelope(config.sensor, self._seq, frame_to_obj(snapshot.frame))
            self._put("frames", _json(envelope))
        live = snapshot.recognizer.gesture
        gesture = None if live is None else live.to_json()
        operator = (snapshot.recognizer.operator_id, gesture)
        if operator != self._last_operator or now - self._operator_sent >= OPERATOR_HEARTBEAT_S:
            self._last_operator = operator
            self._operator_sent = now
            message = {
                "t": snapshot.t,
                "sensor_id": config.sensor.id,
                "operator_id": snapshot.recognizer.operator_id,
                "gesture": gesture,
                "bodies": len(snapshot.recognizer.bodies),
            }
            self._put("operator", _json(message))
        robot = snapshot.robot
        if robot is not None and now - self._state_sent >= 1.0 / config.network.state_rate_hz:
            self._state_sent = now
            self._put("robot", _json(robot_state_message(robot, config)))
            self._put("cmd", _json(command_message(robot, config, snapshot.t)))

    def _on_event(self, record: EventRecord) -> None:
        if self._closed:
            return
        config = self._config
        wire = record.to_json()
        kind = str(wire.get("type", "event"))
        key = keys.event_key(config.network.site, config.sensor.id, kind)
        self._put_key(key, _json(wire), "events")
        if config.network.ros and kind in ("pointing_started", "pointing_updated"):
            messages = self._ros.encode(wire)
            if messages is not None:
                self._put_key(self._keys["target"], messages[0], None)
                self._put_key(self._keys["ray"], messages[1], None)

    # ---- plumbing ----------------------------------------------------------------------------

    def _put(self, name: str, payload: bytes) -> None:
        publisher = self._publishers.get(name)
        if publisher is None:
            return
        try:
            publisher.put(payload)
            if name in self.sent:
                self.sent[name] += 1
        except Exception as error:  # a network problem must never stop the pipeline
            self._failed(error)

    def _put_key(self, key: str, payload: bytes, counter: str | None) -> None:
        try:
            self._session.put(key, payload)
            if counter is not None:
                self.sent[counter] += 1
        except Exception as error:
            self._failed(error)

    def _failed(self, error: Exception) -> None:
        self.errors += 1
        self.last_error = f"{type(error).__name__}: {error}"
        if self.errors <= 3:
            log.warning("zenoh publish failed: %s", self.last_error)

    def _safely(self, action: Any) -> None:
        try:
            action()
        except Exception:
            log.debug("zenoh undeclare failed", exc_info=True)

    def status(self) -> dict[str, Any]:
        return {
            "endpoint": self.endpoint.url(),
            "keys": dict(self._keys),
            "sent": dict(self.sent),
            "errors": self.errors,
            "last_error": self.last_error,
        }

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._unsubscribe()
        with self._lock:
            for publisher in self._publishers.values():
                self._safely(publisher.undeclare)
            self._publishers = {}
        SESSIONS.release(self._session)


def robot_state_message(robot: RobotState, config: PointbotConfig) -> dict[str, Any]:
    """The robot's state without its (growing) trail and hit list."""
    return {
        "robot_id": config.network.robot_id,
        "t": robot.get("t"),
        "robot": robot.get("robot"),
        "command": robot.get("command"),
        "goal_reached": robot.get("goal_reached"),
        "awaiting_command": robot.get("awaiting_command"),
        "paused": robot.get("paused", False),
    }


def command_message(robot: RobotState, config: PointbotConfig, t: float | None) -> dict[str, Any]:
    """The drive command a separate robot process follows; ``stop`` when there is none."""
    command = robot.get("command")
    paused = bool(robot.get("paused", False))
    message: dict[str, Any] = {
        "robot_id": config.network.robot_id,
        "t": t,
        "wall_time": time.time(),
        "stop": command is None or paused,
    }
    if command is not None and not paused:
        message["heading_deg"] = command["heading_deg"]
        message["speed"] = command["speed"]
    return message
