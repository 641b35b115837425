"""The viser scene's content, checked on the server side against a real viser server.

Frames go through the runtime by hand (``process_frame``) and the view draws each snapshot, so
every number the scene shows can be compared with what the pipeline computed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import viser

from app.config import PointbotConfig, preset_config
from app.device.ingest import IngestSource
from app.live.robot_link import SimulationLink
from app.live.runtime import Runtime
from app.pipeline.skeleton import BONES, NUM_JOINTS, Body, Frame, Joint
from app.scene.bodies import MAX_BODIES, OPERATOR, PERSON, REJECTED, pointing_ray
from app.scene.coords import camera_to_world, map_to_world
from app.scene.view import SceneView
from tests.server_support import gesture


@pytest.fixture
def viser_server():
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield server
    server.stop()


def _setup(
    server: viser.ViserServer, config: PointbotConfig, tmp_path
) -> tuple[Runtime, SceneView]:
    runtime = Runtime(
        config, IngestSource(), SimulationLink(config), source_name="test", recordings_dir=tmp_path
    )
    return runtime, SceneView(server, runtime)


def _node_names(server: viser.ViserServer) -> set[str]:
    return set(server.scene._handle_from_node_name)


def test_the_scene_has_every_part_once(viser_server, tmp_path):
    _, view = _setup(viser_server, PointbotConfig(), tmp_path)
    names = _node_names(viser_server)
    for name in (
        "/room/floor",
        "/room/sensor",
        "/room/fov",
        "/people/joints",
        "/people/bones",
        "/people/bands",
        "/people/rays",
        "/people/floor_hits",
        "/topview/rose",
        "/topview/joints",
        "/topview/lines",
        "/hallway/walls",
        "/hallway/goal",
        "/hallway/robot",
        "/hallway/trail",
        "/hallway/wall_hits",
        "/hallway/arrows",
    ):
        assert name in names, name
    # The hallway's walls are the map's, in world metres.
    walls = np.asarray(view.runtime.robot.map_json["walls"])
    expected = map_to_world(walls, z=0.0)
    np.testing.assert_allclose(view.hallway.wall_segments, expected, atol=1e-9)
    centres = view.hallway.walls.batched_positions[:, :2]
    np.testing.assert_allclose(centres, (expected[:, 0, :2] + expected[:, 1, :2]) / 2, atol=1e-5)
    assert len(centres) == len(walls)


def test_a_pointing_gesture_is_drawn_with_its_ray_band_and_top_view(viser_server, tmp_path):
    runtime, view = _setup(viser_server, preset_config("paper"), tmp_path)
    nodes_before = _node_names(viser_server)
    g = gesture(315.0)
    detected = None
    for frame in g.frames:
        events = runtime.process_frame(frame)
        view.draw(runtime.snapshot)
        if any(e["type"] == "pointing_started" for e in events):
            detected = frame
            break
    assert detected is not None
    # Drawing 60 frames created no node: only properties changed.
    assert _node_names(viser_server) == nodes_before

    snapshot = runtime.snapshot
    (body,) = snapshot.recognizer.bodies
    assert body.is_operator and body.phase == "pointing"
    world = camera_to_world(detected.bodies[0].joints)
    positions = view.bodies.joints.batched_positions
    np.testing.assert_allclose(positions[:NUM_JOINTS], world, atol=1e-5)
    assert (view.bodies.joints.batched_colors[int(Joint.Head)] == OPERATOR).all()
    # The unused instances are hidden.
    assert (view.bodies.joints.batched_scales[NUM_JOINTS:] == 0).all()
    # The pointing (left: heading 315 = NW) hand is inside its band: drawn green.
    hand = int(Joint.HandLeft)
    assert tuple(view.bodies.joints.batched_colors[hand]) == (40, 200, 90)

    # The ray starts at the shoulder, passes through the hand, and points at heading 315°.
    ray = pointing_ray(body, snapshot.config)
    assert ray is not None
    start, end = view.bodies.rays.points[0]
    np.testing.assert_allclose(start, world[int(Joint.ShoulderLeft)], atol=1e-5)
    direction = end[:2] - start[:2]
    heading = math.degrees(math.atan2(direction[0], direction[1])) % 360.0
    assert heading == pytest.approx(body.gesture["heading_deg"], abs=0.01)
    assert heading == pytest.approx(315.0, abs=0.5)
    # A horizontal arm never reaches the floor: the marker sits below the ray's end.
    np.testing.assert_allclose(view.bodies.hits.batched_positions[0][:2], end[:2], atol=1e-5)
    # The band is at the shoulders' height, 2 × tolerance thick, green while pointing.
    band_z = view.bodies.bands.batched_positions[:2, 2]
    np.testing.assert_allclose(
        band_z, world[[int(Joint.ShoulderLeft), int(Joint.ShoulderRight)], 2]
    )
    thickness = view.bodies.bands.batched_scales[:2, 2]
    np.testing.assert_allclose(thickness, 2 * snapshot.config.detection.tolerance_m, rtol=1e-6)
    assert tuple(view.bodies.bands.batched_colors[0]) == (40, 200, 90)
    # The top view shows the same vector P the recognizer computed.
    assert view.topview.direction == pytest.approx(tuple(body.gesture["direction"]))
    assert "NW" in view.topview.readout.text


def test_the_robot_and_its_trail_follow_the_simulation(viser_server, tmp_path):
    runtime, view = _setup(viser_server, preset_config("paper"), tmp_path)
    sim = runtime.robot.sim
    sim.command(90.0, 3.0)
    t = 0.0
    for _ in range(60):
        runtime.process_frame(Frame(t))
        t += 1 / 30
    view.draw(runtime.snapshot)
    pose = sim.pose
    np.testing.assert_allclose(
        view.hallway.robot.position, map_to_world(np.array([pose.x, pose.y]), z=0.06), atol=1e-6
    )
    assert pose.x > sim.map.start[0] + 4.0  # it drove east
    trail = view.hallway.trail.points
    drawn = trail[np.linalg.norm(trail[:, 1] - trail[:, 0], axis=1) > 0]
    assert len(drawn) == len(sim.trail) - 1
    np.testing.assert_allclose(drawn[0, 0, :2], map_to_world(np.asarray(sim.trail[0]))[:2])
    # The command arrow points east.
    arrow = view.hallway.arrows.points[1]
    assert arrow[1, 0] > arrow[0, 0] and arrow[1, 1] == pytest.approx(arrow[0, 1])


def _standing(body_id: str, x: float, z: float = 2.5) -> Body:
    g = gesture(0.0, body_id=body_id)
    joints = g.frames[0].bodies[0].joints + np.array([x, 0.0, z - 2.0])
    return Body.from_arrays(body_id, joints)


def test_many_people_noise_and_capacity(viser_server, tmp_path):
    runtime, view = _setup(viser_server, PointbotConfig(), tmp_path)
    bodies = [_standing(str(i), x=-2.0 + 0.5 * i) for i in range(MAX_BODIES + 2)]
    noise = Body.from_arrays("noise", np.random.default_rng(0).uniform(-0.1, 0.1, (25, 3)) + 2.0)
    runtime.process_frame(Frame(0.0, (*bodies, noise)))
    view.draw(runtime.snapshot)
    assert view.bodies.drawn == MAX_BODIES and view.bodies.hidden == 3
    colors = view.bodies.joints.batched_colors.reshape(MAX_BODIES, NUM_JOINTS, 3)
    heads = colors[:, int(Joint.Head)]
    rejected_rows = [i for i in range(MAX_BODIES) if (heads[i] == REJECTED).all()]
    person_rows = [i for i in range(MAX_BODIES) if (heads[i] == PERSON).all()]
    # No operator yet: plausible people are drawn blue, noise red (sorted last, maybe cut).
    assert len(person_rows) + len(rejected_rows) == MAX_BODIES
    assert len(person_rows) >= MAX_BODIES - 1
    stats = view.stats()
    assert stats["bodies_hidden"] == 3 and stats["errors"] == 0


def test_inferred_joints_are_dimmed(viser_server, tmp_path):
    runtime, view = _setup(viser_server, preset_config("paper"), tmp_path)
    body = _standing("1", x=0.0)
    tracking = body.tracking.copy()
    tracking[int(Joint.KneeLeft)] = 1
    runtime.process_frame(Frame(0.0, (Body.from_arrays("1", body.joints, tracking),)))
    view.draw(runtime.snapshot)
    colors = view.bodies.joints.batched_colors
    assert tuple(colors[int(Joint.KneeRight)]) == tuple(PERSON)
    dimmed = colors[int(Joint.KneeLeft)].astype(int)
    # Faded towards grey: closer to (200, 200, 200) than the body's colour is.
    assert np.abs(dimmed - 200).sum() < np.abs(PERSON.astype(int) - 200).sum()
    bones = view.bodies.bones.colors
    knee_bones = [i for i, (a, b) in enumerate(BONES) if Joint.KneeLeft in (a, b)]
    assert all(tuple(bones[i, 0]) == tuple(dimmed) for i in knee_bones)


def test_the_sensor_yaw_turns_the_room_and_the_people(viser_server, tmp_path):
    runtime, view = _setup(viser_server, preset_config("paper"), tmp_path)
    runtime.patch_config({"sensor": {"yaw_deg": 90.0}})
    body = _standing("1", x=0.0, z=2.0)
    runtime.process_frame(Frame(0.0, (body,)))
    view.draw(runtime.snapshot)
    spine = view.bodies.joints.batched_positions[int(Joint.SpineBase)]
    # Facing west (yaw 90: the view axis points at heading 270), a person 2 m in front is west.
    assert spine[0] == pytest.approx(-2.0, abs=0.05) and spine[1] == pytest.approx(0.0, abs=0.05)
    forward = view.room.sensor.wxyz
    assert view.room.yaw == 90.0 and not np.allclose(forward, (1, 0, 0, 0))


def test_scene_cost_measurement_draws_six_bodies():
    from app.bench.scene_cost import measure_scene_cost, synthetic_crowd

    crowd = synthetic_crowd(6, 40)
    assert len(crowd) == 40 and all(len(f.bodies) == 6 for f in crowd)
    assert [b.id for b in crowd[0].bodies] == ["1", "2", "3", "4", "5", "6"]
    result = measure_scene_cost(6, 30)
    assert result["bodies_drawn"] == 6 and result["frames"] == 30
    assert result["budget_ms"] == pytest.approx(1000 / 30, abs=1e-3)
    assert result["scene_ms_mean"] > 0 and result["pipeline_ms_mean"] > 0


class _FakeClient:
    """Stands in for a browser in a GUI event: records the notifications it is shown."""

    def __init__(self) -> None:
        self.notifications: list[dict] = []

    def add_notification(self, **kwargs) -> None:
        self.notifications.append(kwargs)


def _browser_sets(handle, value, client: _FakeClient) -> None:
    """What viser does when a browser moves a control: set the value, run the callbacks."""
    handle._impl.value = value
    for callback in handle._impl.update_cb:
        callback(viser.GuiEvent(client=client, client_id=1, target=handle))


def test_gui_controls_patch_the_config_and_follow_it(viser_server, tmp_path):
    runtime, view = _setup(viser_server, PointbotConfig(), tmp_path)
    handles = view.gui.bindings.handles
    client = _FakeClient()
    _browser_sets(handles["detection.hold_s"], 0.75, client)
    assert runtime.config.detection.hold_s == 0.75
    assert runtime.bus.since(0)[-1]["origin"] == "gui"
    # A refused value springs back and the browser is told why.
    _browser_sets(handles["speed.h_min_m"], 0.9, client)
    assert runtime.config.speed.h_min_m == -0.6
    assert handles["speed.h_min_m"].value == -0.6
    assert (
        client.notifications and "h_min_m must be below h_max_m" in client.notifications[0]["body"]
    )
    assert runtime.input_errors.counts["config"] == 1
    # A change from elsewhere (REST, another browser) moves every bound control.
    runtime.patch_config({"preset": "paper"})
    assert handles["preset"].value == "paper"
    assert handles["filter.enabled"].value is False
    assert handles["detection.require_extension"].value is False
    runtime.patch_config({"robot": {"controller": "open-loop"}, "sensor": {"yaw_deg": 15.0}})
    assert handles["robot.controller"].value == "open-loop"
    assert handles["sensor.yaw_deg"].value == 15.0


def test_slider_ranges_come_from_the_config_model(viser_server, tmp_path):
    from app.scene.bindings import field_info

    assert field_info("detection.hold_s")[:2] == (0.0, 10.0)
    assert field_info("detection.tolerance_m")[:2] == (0.0, 0.5)
    assert "paper: 13 cm" in field_info("detection.tolerance_m")[2]
    _, view = _setup(viser_server, PointbotConfig(), tmp_path)
    tolerance = view.gui.bindings.handles["detection.tolerance_m"]
    assert (tolerance.min, tolerance.max) == (0.01, 0.5)
    assert "paper: 13 cm" in tolerance.hint


def test_wall_hits_are_marked_where_the_robot_touched(viser_server, tmp_path):
    config = preset_config("paper").patched({"robot": {"controller": "open-loop"}})
    runtime, view = _setup(viser_server, config, tmp_path)
    sim = runtime.robot.sim
    sim.command(0.0, 5.0)  # north from the start: straight into the corridor's wall
    t = 0.0
    events = []
    for _ in range(90):
        events += runtime.process_frame(Frame(t))
        t += 1 / 30
    view.draw(runtime.snapshot)
    hits = [e for e in events if e["type"] == "wall_hit"]
    assert len(hits) == 1 and sim.wall_hits == 1
    marker = view.hallway.hits.batched_positions[0]
    np.testing.assert_allclose(
        marker[:2], map_to_world(np.asarray(hits[0]["point"]))[:2], atol=1e-5
    )
    assert view.hallway.hits.batched_scales[0] > 0 and view.hallway.hits.batched_scales[1] == 0
