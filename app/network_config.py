"""The network sections of the config: how a pointbot appears on zenoh, and how a hub fuses.

Part of the one config model (:class:`app.config.PointbotConfig` holds them as ``network`` and
``hub``); see docs/interop.md for what each key expression and rule does.
"""

from __future__ import annotations

from pydantic import Field

from app.config_section import Section as _Section


class NetworkConfig(_Section):
    """How this pointbot appears on a zenoh network (see docs/interop.md)."""

    site: str = Field(
        default="site",
        min_length=1,
        max_length=64,
        pattern=r"^[A-Za-z0-9_\-]+$",
        description="The site's name, the second part of every key expression.",
    )
    robot_id: str = Field(
        default="robot",
        min_length=1,
        max_length=64,
        pattern=r"^[A-Za-z0-9_\-]+$",
        description="The robot this pointbot drives (key pointbot/<site>/robots/<id>/...).",
    )
    ros: bool = Field(
        default=True,
        description="Also publish the pointing target (geometry_msgs/PoseStamped) and ray "
        "(visualization_msgs/Marker) CDR-encoded under ROS-style keys.",
    )
    multicast_scouting: bool = Field(
        default=False,
        description="Let zenoh discover peers by UDP multicast (off: endpoints only).",
    )
    state_rate_hz: float = Field(
        default=10.0, gt=0.0, le=100.0, description="Robot state and drive commands per second."
    )


class HubConfig(_Section):
    """A hub fusing several sensors' frames in the map frame (``--source zenoh://.../*/frames``)."""

    merge_distance_m: float = Field(
        default=0.5,
        gt=0.0,
        le=3.0,
        description="Bodies of different sensors whose torsos (SpineBase..SpineShoulder "
        "midpoint) are this close on the floor (m) are one person.",
    )
    sensor_timeout_s: float = Field(
        default=0.5,
        gt=0.0,
        le=30.0,
        description="A sensor silent this long (s) is stalled: its bodies leave the fused "
        "view, so a gesture only it saw ends and the robot stops.",
    )
    tick_hz: float = Field(
        default=20.0,
        gt=0.0,
        le=200.0,
        description="Without arriving frames the hub still advances its clock this often, so "
        "the dead-man rules fire when every sensor falls silent.",
    )
