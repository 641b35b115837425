"""``--source zenoh://HOST:PORT/pointbot/<site>/<sensor|*>/frames``: sensors over zenoh, fused.

The source subscribes to one sensor's frames or, with a wildcard, to several. Every message
carries its sensor's id and pose (:mod:`app.interop.keys`), so each sensor's bodies go into the
level frame (the map in camera axes: X east, Y up, Z south; app.pipeline.map_frame) and the bodies
of all fresh sensors are associated and fused into one frame (:mod:`app.interop.fusion`). The
receiving pointbot's own sensor pose is therefore the level frame's (``prepare_config`` in
:mod:`app.interop.hub`), and its recognizer's headings are map headings.

Time: the fused frames carry the hub's clock (seconds since the source started), since sensors'
clocks are unrelated. A frame is released as soon as a message arrives (queued messages are
taken together); with no message for ``1 / hub.tick_hz`` the source still releases a frame of
what is fresh, so the recognizer's timeouts run when every sensor is silent.

Dead-man: a sensor silent for ``hub.sensor_timeout_s`` is *stalled*: its bodies leave the fused
frames at once (a person only it saw is lost: the gesture ends with ``body_lost`` after
``detection.tracking_grace_s`` and the robot stops on ``tracking_lost``) and a ``sensor_stalled``
notice is queued for the event bus (``sensor_resumed`` when it comes back). Bad messages are
counted with what and where, never raised.
"""

from __future__ import annotations

import contextlib
import logging
import queue
import threading
import time
from dataclasses import dataclass
from typing import Any

import orjson

from app.config import HubConfig, PointbotConfig
from app.device.frame_format import FrameFormatError, frame_from_obj
from app.device.source import SourceCounters, SourceStatus
from app.interop import keys
from app.interop.endpoints import SESSIONS, parse_endpoint
from app.interop.fusion import Associator, View
from app.pipeline.map_frame import SensorPose
from app.pipeline.skeleton import Frame

log = logging.getLogger("pointbot.interop")

#: Messages waiting for the pipeline; beyond this the oldest are dropped (and counted).
QUEUE_LIMIT = 512
#: A message larger than this is rejected unread.
MAX_MESSAGE_BYTES = 1 << 20


@dataclass(slots=True)
class SensorFeed:
    """What the source knows of one sensor."""

    sensor_id: str
    pose: SensorPose
    views: list[View]
    arrival: float
    wall_time: float
    frame_t: float
    frames: int = 0
    stalled: bool = False


class ZenohFrameSource:
    """A :class:`~app.device.source.FrameSource` over zenoh (see the module docstring)."""

    def __init__(self, url: str, config: PointbotConfig | None = None) -> None:
        config = config or PointbotConfig()
        if url.startswith("//"):  # the registry's zenoh:ARGUMENT split
            url = f"zenoh:{url}"
        self.endpoint = parse_endpoint(
            url, default_mode="listen", default_key=keys.frames_key(config.network.site)
        )
        self.name = f"zenoh:{self.endpoint.key}"
        self.hub: HubConfig = config.hub
        self._multicast = config.network.multicast_scouting
        self._queue: queue.Queue[tuple[str, bytes, float]] = queue.Queue(QUEUE_LIMIT)
        self._feeds: dict[str, SensorFeed] = {}
        self._associator = Associator(self.hub.merge_distance_m)
        self._notices: list[dict[str, Any]] = []
        self._lock = threading.Lock()
        self._session: Any = None
        self._subscriber: Any = None
        self._stopped = threading.Event()
        self._t0 = time.monotonic()
        self._last_t = -1.0
        self._counts = SourceCounters()
        self.last_origin_wall_time: float | None = None
        """Sensor wall time of the newest message in the last released frame (latency)."""

    # ---- FrameSource ---------------------------------------------------------------------------

    def start(self) -> None:
        if self._session is not None:
            return
        self._stopped.clear()
        self._session = SESSIONS.acquire(self.endpoint, self._multicast)
        self._subscriber = self._session.declare_subscriber(self.endpoint.key, self._on_sample)

    def stop(self) -> None:
        self._stopped.set()
        subscriber, session = self._subscriber, self._session
        self._subscriber = self._session = None
        if subscriber is not None:
            try:
                subscriber.undeclare()
            except Exception:
                log.debug("undeclare failed", exc_info=True)
        if session is not None:
            SESSIONS.release(session)

    def set_config(self, config: PointbotConfig) -> None:
        """Applies new hub thresholds (merge distance, timeout, tick) from the next frame on."""
        self.hub = config.hub
        self._associator.merge_distance_m = config.hub.merge_distance_m

    def read(self, timeout: float | None = None) -> Frame | None:
        if self._session is None and not self._stopped.is_set():
            self.start()
        if self._stopped.is_set():
            return None
        tick = 1.0 / self.hub.tick_hz
        wait = tick if timeout is None else min(timeout, tick)
        newest_wall: float | None = None
        try:
            item = self._queue.get(timeout=wait)
        except queue.Empty:
            item = None
        while item is not None:
            wall = self._ingest(*item)
            if wall is not None:
                newest_wall = wall if newest_wall is None else max(newest_wall, wall)
            try:
                item = self._queue.get_nowait()
            except queue.Empty:
                item = None
        if self._stopped.is_set():
            return None
        frame = self._fused_frame()
        self.last_origin_wall_time = newest_wall
        return frame

    def status(self) -> SourceStatus:
        now = time.monotonic()
        sensors = {
            feed.sensor_id: {
                "frames": feed.frames,
                "age_s": round(now - feed.arrival, 3),
                "stalled": feed.stalled,
                "bodies": len(feed.views),
            }
            for feed in self._feeds.values()
        }
        return self._counts.status(
            self.name,
            connected=self._session is not None,
            running=self._session is not None,
            finished=False,
            detail={"endpoint": self.endpoint.url(), "key": self.endpoint.key, "sensors": sensors},
        )

    def drain_notices(self) -> list[dict[str, Any]]:
        """``sensor_stalled`` / ``sensor_resumed`` notices since the last call (for the bus)."""
        with self._lock:
            notices, self._notices = self._notices, []
        return notices

    # ---- internals -------------------------------------------------------------------------------

    def _on_sample(self, sample: Any) -> None:
        """zenoh's callback thread: hand the bytes over, never block."""
        payload = sample.payload.to_bytes()
        item = (str(sample.key_expr), payload, time.monotonic())
        try:
            self._queue.put_nowait(item)
        except queue.Full:
            with contextlib.suppress(queue.Empty):
                self._queue.get_nowait()
            self._counts.dropped += 1
            self._queue.put_nowait(item)

    def _ingest(self, key: str, payload: bytes, arrival: float) -> float | None:
        where = f"zenoh {key}"
        try:
            if len(payload) > MAX_MESSAGE_BYTES:
                raise ValueError(f"{where}: message of {len(payload)} bytes is over 1 MiB")
            try:
                message = orjson.loads(payload)
            except orjson.JSONDecodeError as error:
                raise ValueError(f"{where}: not JSON: {error}") from None
            if not isinstance(message, dict) or "frame" not in message:
                raise ValueError(f"{where}: expected an object with sensor, seq, wall_time, frame")
            sensor = keys.sensor_from_block(message.get("sensor"), where)
            frame = frame_from_obj(message["frame"], f"{where}: frame")
        except (ValueError, FrameFormatError) as error:
            self._counts.error(str(error)[:500])
            return None
        wall = message.get("wall_time")
        wall = float(wall) if isinstance(wall, int | float) else time.time()
        feed = self._feeds.get(sensor.id)
        pose = SensorPose.from_config(sensor)
        views = [
            View(sensor.id, body.id, pose.to_level(body.joints), body.tracking)
            for body in frame.bodies
        ]
        if feed is None:
            feed = self._feeds[sensor.id] = SensorFeed(
                sensor.id, pose, views, arrival, wall, frame.t
            )
        feed.pose, feed.views, feed.arrival, feed.wall_time, feed.frame_t = (
            pose,
            views,
            arrival,
            wall,
            frame.t,
        )
        feed.frames += 1
        if feed.stalled:
            feed.stalled = False
            self._notice("sensor_resumed", feed)
        return wall

    def _fused_frame(self) -> Frame:
        now = time.monotonic()
        fresh: list[View] = []
        for feed in self._feeds.values():
            if now - feed.arrival > self.hub.sensor_timeout_s:
                if not feed.stalled:
                    feed.stalled = True
                    self._notice("sensor_stalled", feed, now)
                continue
            fresh.extend(feed.views)
        t = max(now - self._t0, self._last_t + 1e-6)
        self._last_t = t
        bodies = self._associator.fuse(fresh, now)
        self._counts.delivered(t)
        return Frame(t, bodies)

    def _notice(self, kind: str, feed: SensorFeed, now: float | None = None) -> None:
        notice: dict[str, Any] = {"type": kind, "sensor_id": feed.sensor_id}
        if now is not None:
            notice["silent_s"] = round(now - feed.arrival, 3)
        with self._lock:
            self._notices.append(notice)


def open_with_config(config: PointbotConfig | None, _robot: Any, url: str) -> ZenohFrameSource:
    """The registry's opener when a config is at hand (its site and hub thresholds)."""
    return ZenohFrameSource(url, config)
