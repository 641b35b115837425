"""The hallway map: the paper's figures as data, and walls derived exactly from the centre line."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import numpy as np
import pytest

from app.config import RobotConfig
from app.robot_sim.geometry import distances_to_walls
from app.robot_sim.map import corridor_walls, load_map, parse_map


@pytest.fixture(scope="module")
def hallway():
    return load_map("hallway")


def test_hallway_has_the_papers_ten_corners_and_187_px(hallway) -> None:
    assert len(hallway.corners) == 10
    assert hallway.path_length == pytest.approx(187.0, rel=0.01)
    assert hallway.path_length == pytest.approx(187.0, abs=1e-9)  # exactly, in fact
    assert len(hallway.path) == 12


def test_start_bottom_left_goal_top_left(hallway) -> None:
    xs, ys = hallway.path[:, 0], hallway.path[:, 1]
    assert hallway.start.tolist() == [xs.min(), ys.min()]
    assert hallway.goal.tolist() == [xs.min(), ys.max()]


def test_start_and_goal_inside_corridors_with_room_for_the_robot(hallway) -> None:
    radius = RobotConfig().radius
    for point in (hallway.start, hallway.goal, *hallway.corners):
        assert hallway.contains(point)
        assert distances_to_walls(point, hallway.walls).min() == pytest.approx(3.0)
        assert distances_to_walls(point, hallway.walls).min() > radius
    assert not hallway.contains(np.array([0.0, 0.0]))
    assert not hallway.contains(np.array([17.0, 12.0]))  # between two corridors


def test_corridors_do_not_touch_each_other(hallway) -> None:
    """Non-adjacent corridor centre lines are more than a width (plus a wall gap) apart."""
    path, width = hallway.path, hallway.corridor_width
    segments = list(itertools.pairwise(path))
    for i, (a, b) in enumerate(segments):
        samples = a + np.linspace(0, 1, 50)[:, None] * (b - a)
        for j, (c, d) in enumerate(segments):
            if abs(i - j) <= 1:
                continue
            wall = np.array([[c, d]])
            gaps = [distances_to_walls(p, wall)[0] for p in samples]
            assert min(gaps) >= width + 1.0, (i, j)


def test_walls_are_the_centre_line_offset_by_half_the_width() -> None:
    # An L: east 10, then north 10, width 2.
    walls = corridor_walls(np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]]), 2.0)
    expected = [
        [[-1.0, 1.0], [9.0, 1.0]],  # left (north) wall of the first corridor: inner corner
        [[9.0, 1.0], [9.0, 11.0]],
        [[-1.0, -1.0], [11.0, -1.0]],  # right wall: outer corner
        [[11.0, -1.0], [11.0, 11.0]],
        [[-1.0, 1.0], [-1.0, -1.0]],  # cap behind the start
        [[9.0, 11.0], [11.0, 11.0]],  # cap beyond the goal
    ]
    assert walls.tolist() == expected


def test_hallway_walls_count_and_bounds(hallway) -> None:
    # Two walls per corridor plus two end caps.
    assert hallway.walls.shape == (2 * 11 + 2, 2, 2)
    assert hallway.walls[..., 0].min() == 2.0 and hallway.walls[..., 0].max() == 34.0
    assert hallway.walls[..., 1].min() == 2.0 and hallway.walls[..., 1].max() == 71.0


def test_progress_and_point_ahead(hallway) -> None:
    assert hallway.progress(np.array([10.0, 5.5])) == (0, 19.0)
    # 3 px before the first corner, 10 px ahead: 7 px up the second corridor.
    assert hallway.point_ahead(np.array([26.0, 5.0]), 10.0).tolist() == [29.0, 12.0]
    assert hallway.point_ahead(np.array([26.0, 5.0]), 2.0).tolist() == [28.0, 5.0]
    assert hallway.point_ahead(np.array([6.0, 68.0]), 50.0).tolist() == [5.0, 68.0]


def test_to_json_round_trips(hallway) -> None:
    data = json.loads(json.dumps(hallway.to_json()))
    assert data["corners"] == 10 and data["path_length"] == 187.0
    assert len(data["walls"]) == 24
    again = parse_map({"corridor_width": data["corridor_width"], "path": data["path"]})
    assert np.array_equal(again.walls, hallway.walls)


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"path": [[0, 0], [1, 0]]}, "corridor_width"),
        ({"corridor_width": -1, "path": [[0, 0], [1, 0]]}, "positive"),
        ({"corridor_width": 2, "path": [[0, 0]]}, "at least two"),
        ({"corridor_width": 2, "path": [[0, 0], [float("nan"), 1]]}, "at least two"),
        ({"corridor_width": 2, "path": [[0, 0], [0, 0], [1, 0]]}, "repeated"),
        ({"corridor_width": 2, "path": [[0, 0], [1, 0]], "extra_walls": [[1, 2]]}, "extra_walls"),
    ],
)
def test_bad_maps_say_what_is_wrong(data, message) -> None:
    with pytest.raises(ValueError, match=message):
        parse_map(data)


def test_load_map_errors_name_the_file(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="not found"):
        load_map(tmp_path / "missing.json")
    broken = tmp_path / "broken.json"
    broken.write_text("{not json", encoding="utf-8")
    with pytest.raises(ValueError, match=r"broken\.json"):
        load_map(broken)
    good = tmp_path / "l.json"
    good.write_text(json.dumps({"corridor_width": 2, "path": [[0, 0], [4, 0]]}), "utf-8")
    assert load_map(good).path_length == 4.0
