"""ROS 2 messages for a pointing event: the target as PoseStamped, the ray as a Marker arrow.

ROS users expect a pointing target as ``geometry_msgs/msg/PoseStamped`` and a ray as
``visualization_msgs/msg/Marker``. Both are built from an event's map-frame fields
(:mod:`app.pipeline.map_frame`) in the ``map`` frame and CDR-encoded with mcap-ros2-support's
encoder, the same bytes a ROS 2 node would send: MCAP recordings store them, and on zenoh they
go out under keys that zenoh-bridge-ros2dds maps one to one onto ROS 2 topics.

The target is where the ray meets the floor; a ray that never does (an arm above the horizon)
gets a target ``TARGET_FALLBACK_M`` along its floor direction. The target's orientation faces
along the pointed heading (x axis forward, REP-103). The Marker definitions are ROS 2 Humble's
(Jazzy appended texture fields; the schema travels with every MCAP file, so Foxglove reads both).
"""

from __future__ import annotations

import math
from typing import Any

from mcap_ros2._dynamic import serialize_dynamic

SEP = "=" * 80

_TIME = "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"
_HEADER = "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
_POINT = "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n"
_QUAT = "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"
_POSE = "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n"
_VEC3 = "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"
_COLOR = "MSG: std_msgs/ColorRGBA\nfloat32 r\nfloat32 g\nfloat32 b\nfloat32 a\n"
_DURATION = "MSG: builtin_interfaces/Duration\nint32 sec\nuint32 nanosec\n"


def _concat(main: str, *deps: str) -> str:
    return main + "".join(f"{SEP}\n{dep}" for dep in deps)


POSE_STAMPED = "geometry_msgs/msg/PoseStamped"
POSE_STAMPED_DEF = _concat(
    "std_msgs/Header header\ngeometry_msgs/Pose pose\n", _HEADER, _TIME, _POSE, _POINT, _QUAT
)
MARKER = "visualization_msgs/msg/Marker"
MARKER_DEF = _concat(
    "int32 ARROW=0\nint32 ADD=0\nint32 DELETE=2\n"
    "std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\n"
    "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\n"
    "builtin_interfaces/Duration lifetime\nbool frame_locked\ngeometry_msgs/Point[] points\n"
    "std_msgs/ColorRGBA[] colors\nstring text\nstring mesh_resource\n"
    "bool mesh_use_embedded_materials\n",
    _HEADER,
    _TIME,
    _POSE,
    _POINT,
    _QUAT,
    _VEC3,
    _COLOR,
    _DURATION,
)
#: Where the target goes along the floor direction when the ray never meets the floor (m).
TARGET_FALLBACK_M = 3.0
FRAME_ID = "map"


def stamp(t_s: float) -> dict[str, int]:
    sec = math.floor(t_s)
    return {"sec": int(sec), "nanosec": round((t_s - sec) * 1e9) % 1_000_000_000}


def yaw_quaternion(heading_deg: float) -> dict[str, float]:
    """A rotation about z: the x axis along a map heading (clockwise from north)."""
    yaw = math.radians(90.0 - heading_deg)  # ROS yaw: counter-clockwise from east
    return {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2), "w": math.cos(yaw / 2)}


def pointing_messages(event: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]] | None:
    """(PoseStamped, Marker) dicts for a pointing event with map fields; None without them."""
    ray = event.get("map_ray")
    heading = event.get("map_heading_deg")
    if not isinstance(ray, dict) or heading is None:
        return None
    origin = [float(v) for v in ray["origin"]]
    hit = event.get("map_floor_hit") or []
    if len(hit) == 3:
        target = [float(v) for v in hit]
    else:
        east, north = event.get("map_direction") or (0.0, 1.0)
        target = [origin[0] + TARGET_FALLBACK_M * east, origin[1] + TARGET_FALLBACK_M * north, 0.0]
    t = float(event.get("wall_time") or event.get("t") or 0.0)
    header = {"stamp": stamp(t), "frame_id": FRAME_ID}
    point = lambda p: {"x": p[0], "y": p[1], "z": p[2]}  # noqa: E731
    pose = {
        "header": header,
        "pose": {"position": point(target), "orientation": yaw_quaternion(float(heading))},
    }
    marker = {
        "header": header,
        "ns": f"pointbot/{event.get('sensor_id', 'sensor')}",
        "id": 0,
        "type": 0,  # ARROW: from points[0] to points[1]
        "action": 0,
        "pose": {
            "position": point([0.0, 0.0, 0.0]),
            "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0},
        },
        "scale": {"x": 0.03, "y": 0.06, "z": 0.1},
        "color": {"r": 1.0, "g": 0.55, "b": 0.0, "a": 1.0},
        "lifetime": {"sec": 1, "nanosec": 0},
        "frame_locked": False,
        "points": [point(origin), point(target)],
        "colors": [],
        "text": str(event.get("body_id", "")),
        "mesh_resource": "",
        "mesh_use_embedded_materials": False,
    }
    return pose, marker


class PointingMessages:
    """CDR encoders for the two message types, built once."""

    def __init__(self) -> None:
        self.encode_pose = serialize_dynamic(POSE_STAMPED, POSE_STAMPED_DEF)[POSE_STAMPED]
        self.encode_marker = serialize_dynamic(MARKER, MARKER_DEF)[MARKER]

    def encode(self, event: dict[str, Any]) -> tuple[bytes, bytes] | None:
        messages = pointing_messages(event)
        if messages is None:
            return None
        return bytes(self.encode_pose(messages[0])), bytes(self.encode_marker(messages[1]))
