"""The config's sensor pose, network and hub sections validate what they are given."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from app.config import PointbotConfig


def test_sensor_pose_and_network_defaults() -> None:
    config = PointbotConfig()
    assert config.sensor.id == "sensor"
    assert config.sensor.position_m == [0.0, 0.0, 0.9]
    assert (config.sensor.pitch_deg, config.sensor.roll_deg) == (0.0, 0.0)
    assert config.network.site == "site" and not config.network.multicast_scouting
    assert config.hub.sensor_timeout_s == 0.5 and config.publish == []


@pytest.mark.parametrize(
    ("patch", "problem"),
    [
        ({"sensor": {"id": "front door"}}, "pattern"),
        ({"sensor": {"position_m": [0.0, 1.0]}}, "at least 3"),
        ({"sensor": {"position_m": [0.0, 1.0, float("nan")]}}, "finite"),
        ({"sensor": {"pitch_deg": 120.0}}, "less than or equal to 60"),
        ({"network": {"site": "lab/1"}}, "pattern"),
        ({"hub": {"merge_distance_m": 0.0}}, "greater than 0"),
        ({"publish": ["tcp/127.0.0.1:7447"]}, "zenoh://HOST:PORT"),
    ],
)
def test_bad_values_are_refused_with_the_reason(patch: dict, problem: str) -> None:
    with pytest.raises(ValidationError, match=problem):
        PointbotConfig().patched(patch)
