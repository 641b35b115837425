"""Wiring zenoh into a running pointbot: the hub's notices and the publishers.

:func:`prepare_config` gives a pointbot that consumes ``zenoh://`` frames the level frame's pose
(the fused frames are already in the level frame, see :mod:`app.interop.source`);
:func:`attach` connects the source's ``sensor_stalled`` / ``sensor_resumed`` notices to the event
bus and starts one :class:`~app.interop.publisher.ZenohPublisher` per endpoint.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from app.config import PointbotConfig
from app.device.source import FrameSource
from app.live.runtime import Runtime, Snapshot
from app.pipeline.events import SensorResumed, SensorStalled
from app.pipeline.map_frame import LEVEL_ORIGIN_M

#: The sensor id a zenoh consumer publishes under unless its config names one.
HUB_ID = "hub"


def is_zenoh(spec: object) -> bool:
    return isinstance(spec, str) and spec.startswith("zenoh://")


def prepare_config(config: PointbotConfig) -> PointbotConfig:
    """The level frame's pose (yaw, pitch, roll 0 at :data:`LEVEL_ORIGIN_M`), and the id ``hub``
    for the default id: the fused frames are already in that frame."""
    sensor_id = HUB_ID if config.sensor.id == "sensor" else config.sensor.id
    return config.patched(
        {
            "sensor": {
                "id": sensor_id,
                "position_m": list(LEVEL_ORIGIN_M),
                "yaw_deg": 0.0,
                "pitch_deg": 0.0,
                "roll_deg": 0.0,
            }
        }
    )


def notice_event(notice: dict[str, Any], t: float | None) -> SensorStalled | SensorResumed:
    """A source notice as its typed event."""
    if notice["type"] == "sensor_stalled":
        return SensorStalled(t=t, sensor_id=notice["sensor_id"], silent_s=notice.get("silent_s"))
    return SensorResumed(t=t, sensor_id=notice["sensor_id"])


def attach(runtime: Runtime, source: FrameSource, publish: Sequence[str]) -> list[Any]:
    """Hub notices onto the bus, and the publishers; returns the publishers (to close)."""
    from app.interop.source import ZenohFrameSource

    if isinstance(source, ZenohFrameSource):
        hub_source = source

        def notices(snapshot: Snapshot) -> None:
            for notice in hub_source.drain_notices():
                runtime.bus.publish(notice_event(notice, snapshot.t))

        runtime.add_frame_hook(notices)
        runtime.on_config(lambda new, _origin: hub_source.set_config(new))
    publishers: list[Any] = []
    if publish:
        from app.interop.publisher import ZenohPublisher

        # A hub's input is already on the network: it publishes what it decided, not frames.
        frames = not isinstance(source, ZenohFrameSource)
        try:
            for url in dict.fromkeys(publish):
                publishers.append(ZenohPublisher(runtime, url, publish_frames=frames))
        except BaseException:
            for publisher in publishers:
                publisher.close()
            raise
    return publishers
