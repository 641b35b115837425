"""Equations 1 and 2, headings and compass labels: exact values."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from app.config import SpeedConfig
from app.pipeline.geometry import (
    compass_label,
    heading_deg,
    heading_difference_deg,
    speed_from_height,
    top_view_direction,
)

COMPASS = {"N": 0, "NE": 45, "E": 90, "SE": 135, "S": 180, "SW": 225, "W": 270, "NW": 315}


@pytest.mark.parametrize(("label", "heading"), COMPASS.items())
def test_eight_compass_directions_exact(label: str, heading: float) -> None:
    # Paper's pose: north is −Z, east is +X in camera space.
    x, z = math.sin(math.radians(heading)), -math.cos(math.radians(heading))
    shoulder = (0.2, 1.4, 2.0)
    hand = (0.2 + 0.6 * x, 1.4, 2.0 + 0.6 * z)
    direction = top_view_direction(shoulder, hand)
    assert direction is not None
    assert direction == pytest.approx((x, z), abs=1e-12)
    assert heading_deg(direction) == pytest.approx(heading, abs=1e-9)
    assert compass_label(heading_deg(direction)) == label


def test_equation_1_ignores_heights() -> None:
    level = top_view_direction((0.0, 1.4, 2.0), (0.3, 1.4, 1.6))
    raised = top_view_direction((0.0, 1.4, 2.0), (0.3, 1.9, 1.6))
    lowered = top_view_direction((0.0, 1.4, 2.0), (0.3, 0.2, 1.6))
    assert level == raised == lowered == pytest.approx((0.6, -0.8), abs=1e-12)


def test_vertical_line_has_no_direction() -> None:
    assert top_view_direction((0.1, 1.4, 2.0), (0.1, 0.8, 2.0)) is None


def test_compass_sector_edges() -> None:
    assert compass_label(22.49) == "N"
    assert compass_label(22.5) == "NE"
    assert compass_label(337.49) == "NW"
    assert compass_label(337.5) == "N"
    assert compass_label(359.99) == "N"


@pytest.mark.parametrize(
    ("h", "speed"),
    [(-0.6, 1.0), (0.6, 4.0), (0.0, 2.5), (-0.3, 1.75), (0.3, 3.25), (-1.5, 1.0), (0.9, 4.0)],
)
def test_equation_2_signed_and_clamped(h: float, speed: float) -> None:
    assert speed_from_height(h, SpeedConfig()) == pytest.approx(speed, abs=1e-12)


def test_equation_2_follows_the_configured_range() -> None:
    config = SpeedConfig(v_min=0.5, v_max=1.5, h_min_m=-0.2, h_max_m=0.3)
    assert speed_from_height(-0.2, config) == pytest.approx(0.5)
    assert speed_from_height(0.05, config) == pytest.approx(1.0)
    assert speed_from_height(0.3, config) == pytest.approx(1.5)


def test_speed_range_must_be_ordered() -> None:
    with pytest.raises(ValueError, match="h_min_m must be below h_max_m"):
        SpeedConfig(h_min_m=0.5, h_max_m=0.5)


finite = st.floats(min_value=-5, max_value=5, allow_nan=False)


@given(finite, finite, finite, finite, finite, finite)
def test_direction_is_unit_length(ax: float, ay: float, az: float, bx: float, by: float, bz: float):
    direction = top_view_direction((ax, ay, az), (bx, by, bz))
    if direction is not None:
        assert math.hypot(*direction) == pytest.approx(1.0, abs=1e-9)


@given(finite, finite, finite, finite, st.floats(-3, 3), st.floats(-3, 3))
def test_direction_invariant_to_vertical_offsets(
    ax: float, az: float, bx: float, bz: float, dy_a: float, dy_b: float
) -> None:
    base = top_view_direction((ax, 1.0, az), (bx, 1.0, bz))
    moved = top_view_direction((ax, 1.0 + dy_a, az), (bx, 1.0 + dy_b, bz))
    assert base == moved


@given(st.floats(0, 360, exclude_max=True), st.floats(-180, 180))
def test_sensor_yaw_rotates_every_heading(heading: float, yaw: float) -> None:
    x, z = math.sin(math.radians(heading)), -math.cos(math.radians(heading))
    rotated = heading_deg((x, z), yaw_deg=yaw)
    assert heading_difference_deg(rotated, heading + yaw) == pytest.approx(0.0, abs=1e-7)
    assert 0.0 <= rotated < 360.0
