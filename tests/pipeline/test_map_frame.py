"""The map frame: the sensor pose's conventions, exact, and events in map terms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.config import PointbotConfig
from app.interop.synthetic_site import SitePerson, aim_after, site_recordings
from app.pipeline.geometry import heading_difference_deg
from app.pipeline.map_frame import SensorPose, floor_hit, map_heading_deg
from app.pipeline.recognizer import Recognizer

FORWARD, UP, LEFT = np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0]), np.array([1.0, 0, 0])


def test_default_pose_faces_south_from_0_9_m() -> None:
    pose = SensorPose.from_config(PointbotConfig().sensor)
    assert pose.to_map(np.array([0.0, 0.0, 2.0])) == pytest.approx([0.0, -2.0, 0.9])
    assert pose.vector_to_map(LEFT) == pytest.approx([1.0, 0.0, 0.0])  # its left is east
    assert pose.vector_to_map(UP) == pytest.approx([0.0, 0.0, 1.0])


def test_yaw_pitch_roll_conventions() -> None:
    # Yaw 90 clockwise from south: facing west.
    assert SensorPose.from_angles("s", (0, 0, 1), yaw_deg=90).vector_to_map(FORWARD) == (
        pytest.approx([-1.0, 0.0, 0.0], abs=1e-12)
    )
    # Pitch 30 down: the view axis dips below the horizon.
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    pitched = SensorPose.from_angles("s", (0, 0, 1), pitch_deg=30)
    assert pitched.vector_to_map(FORWARD) == pytest.approx([0.0, -c, -s], abs=1e-12)
    # Roll 90 clockwise seen from behind: the sensor's up turns to its right (west, facing south).
    rolled = SensorPose.from_angles("s", (0, 0, 1), roll_deg=90)
    assert rolled.vector_to_map(UP) == pytest.approx([-1.0, 0.0, 0.0], abs=1e-12)
    assert rolled.vector_to_map(FORWARD) == pytest.approx([0.0, -1.0, 0.0], abs=1e-12)


def test_round_trip_and_floor_hit() -> None:
    pose = SensorPose.from_angles("s", (3.0, -1.0, 1.7), yaw_deg=-33, pitch_deg=12, roll_deg=-4)
    points = np.array([[0.1, 0.2, 2.5], [-1.0, -0.5, 4.0]])
    assert pose.from_map(pose.to_map(points)) == pytest.approx(points, abs=1e-12)
    d = np.array([1.0, 0.0, -1.0]) / math.sqrt(2)
    assert floor_hit(np.array([0.0, 0.0, 1.0]), d) == pytest.approx((1.0, 0.0, 0.0))
    assert floor_hit(np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])) is None
    assert map_heading_deg(1.0, 0.0) == 90.0 and map_heading_deg(0.0, -1.0) == 180.0


@pytest.mark.parametrize(
    "sensor",
    [
        {"id": "level", "position_m": [0.0, 0.0, 0.9], "yaw_deg": 20.0},
        {"id": "tilted", "position_m": [4.0, 0.5, 1.6], "yaw_deg": -40.0, "pitch_deg": 15.0,
         "roll_deg": 5.0},
        {"id": "high", "position_m": [-3.0, 2.0, 2.4], "yaw_deg": -50.0, "pitch_deg": 25.0},
    ],
)  # fmt: skip
def test_events_hit_the_pointed_floor_point_from_any_pose(sensor: dict) -> None:
    config = PointbotConfig().patched({"sensor": sensor})
    target, stand = (8.0, 0.5), (2.0, -2.5)
    person = SitePerson("p", *stand, facing_deg=60.0, target=aim_after(0.5, target))
    frames = site_recordings([SensorPose.from_config(config.sensor)], [person], 2.5)
    recognizer = Recognizer(config)
    events = [e for f in frames[sensor["id"]] for e in recognizer.process(f)]
    started = [e for e in events if e.type == "pointing_started"]
    assert len(started) == 1
    event = started[0]
    assert event.sensor_id == sensor["id"]
    assert event.map_floor_hit is not None
    assert event.map_floor_hit[:2] == pytest.approx(target, abs=0.02)
    bearing = math.degrees(math.atan2(target[0] - stand[0], target[1] - stand[1]))
    assert heading_difference_deg(event.map_heading_deg or 0.0, bearing) < 1.5


@pytest.mark.parametrize("end", ["finish", "source_stalled"])
def test_a_gesture_ended_from_outside_the_stream_keeps_its_map_fields(end: str) -> None:
    # The end of a file and a silent source end the gesture outside process(); its last event
    # must still say which sensor saw it and where on the floor it pointed.
    sensor = {"id": "tilted", "position_m": [4.0, 0.5, 1.6], "yaw_deg": -40.0, "pitch_deg": 15.0}
    config = PointbotConfig().patched({"sensor": sensor})
    target, stand = (8.0, 0.5), (2.0, -2.5)
    person = SitePerson("p", *stand, facing_deg=60.0, target=aim_after(0.5, target))
    frames = site_recordings([SensorPose.from_config(config.sensor)], [person], 2.5)
    recognizer = Recognizer(config)
    for frame in frames["tilted"]:
        recognizer.process(frame)
    events = recognizer.finish() if end == "finish" else recognizer.source_stalled()
    expected = ["pointing_ended"] if end == "finish" else ["pointing_ended", "tracking_lost"]
    assert [e.type for e in events][: len(expected)] == expected
    assert all(e.sensor_id == "tilted" for e in events)
    ended = events[0]
    assert ended.map_floor_hit is not None
    assert ended.map_floor_hit[:2] == pytest.approx(target, abs=0.02)
