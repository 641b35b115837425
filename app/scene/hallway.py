"""The robot's hallway (the paper's Table 3 map): walls, goal, the robot, its trail and command.

Map pixels become world metres through :func:`~app.scene.coords.map_to_world`, so the hallway
lies flat on the floor beside the person, north up like the map. The walls and the goal are
drawn once; per frame only the robot's pose, its command arrow, the trail and the wall hits
change, each a fixed-capacity node.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import viser

from app.robot_sim.state import RobotState
from app.scene.coords import HALLWAY_SCALE, heading_to_world, map_to_world, yaw_wxyz
from app.scene.meshes import box, circle_segments, cylinder, sphere

TRAIL_CAPACITY = 1500
TRAIL_PERIOD_S = 0.2
HIT_CAPACITY = 50
WALL_HEIGHT_M = 0.12
ROBOT_COLOR = (20, 110, 210)
COMMAND_COLOR = np.array([255, 60, 160], np.uint8)
TRAIL_COLOR = np.array([20, 110, 210], np.uint8)


class HallwayLayer:
    def __init__(self, server: viser.ViserServer, map_json: dict[str, Any]) -> None:
        scene = server.scene
        walls = np.asarray(map_json["walls"], dtype=np.float64)
        # Walls as thin boxes (one batched mesh, one instance per wall segment).
        starts, ends = map_to_world(walls[:, 0]), map_to_world(walls[:, 1])
        delta = ends - starts
        lengths = np.linalg.norm(delta[:, :2], axis=1)
        headings = np.degrees(np.arctan2(delta[:, 0], delta[:, 1]))
        box_v, box_f = box()
        self.walls = scene.add_batched_meshes_simple(
            "/hallway/walls",
            box_v,
            box_f,
            batched_wxyzs=np.array([yaw_wxyz(h) for h in headings]),
            batched_positions=(starts + ends) / 2 + [0.0, 0.0, WALL_HEIGHT_M / 2],
            batched_scales=np.stack(
                [np.full(len(walls), 0.025), lengths + 0.025, np.full(len(walls), WALL_HEIGHT_M)],
                axis=1,
            ),
            batched_colors=(95, 100, 110),
            lod="off",
            cast_shadow=False,
            receive_shadow=False,
        )
        self.wall_segments = map_to_world(walls, z=0.0)
        path = np.asarray(map_json["path"], dtype=np.float64)
        centre = map_to_world(np.stack([path[:-1], path[1:]], axis=1), z=0.003)
        self.centre = scene.add_line_segments(
            "/hallway/centre_line", centre, (200, 200, 200), thickness=0.008
        )
        goal = map_to_world(np.asarray(map_json["goal"]), z=0.004)
        cyl_v, cyl_f = cylinder()
        r_goal = float(map_json["goal_radius"]) * HALLWAY_SCALE
        self.goal = scene.add_mesh_simple(
            "/hallway/goal",
            cyl_v * np.array([r_goal, r_goal, 0.005], np.float32),
            cyl_f,
            color=(60, 200, 90),
            position=tuple(goal),
            cast_shadow=False,
            receive_shadow=False,
        )
        start = map_to_world(np.asarray(map_json["start"]), z=0.004)
        self.start_ring = scene.add_line_segments(
            "/hallway/start", circle_segments(start, r_goal * 0.8, 32), (60, 60, 60), thickness=0.01
        )
        scene.add_label("/hallway/goal_label", "goal", position=tuple(goal + [0, 0, 0.15]))
        scene.add_label("/hallway/start_label", "start", position=tuple(start + [0, 0, 0.15]))
        top = map_to_world(np.array([path[:, 0].mean(), path[:, 1].min() - 5.0]), z=0.05)
        self.title = scene.add_label(
            "/hallway/title",
            f"hallway: {map_json['name']}",
            position=tuple(top),
            anchor="center-center",
        )
        self.robot = scene.add_mesh_simple(
            "/hallway/robot",
            cyl_v * np.array([1.0, 1.0, 0.6], np.float32),
            cyl_f,
            color=ROBOT_COLOR,
            position=tuple(start + [0, 0, 0.06]),
            scale=1.5 * HALLWAY_SCALE,
        )
        # The robot's heading (a nose) and its command (heading, length ∝ speed).
        self.arrows = scene.add_line_segments(
            "/hallway/arrows",
            np.zeros((2, 2, 3)),
            np.array([[[255, 255, 255]] * 2, [COMMAND_COLOR] * 2], np.uint8),
            thickness=0.03,
        )
        self.trail = scene.add_line_segments(
            "/hallway/trail",
            np.zeros((TRAIL_CAPACITY, 2, 3)),
            TRAIL_COLOR,
            thickness=0.012,
        )
        vertices, faces = sphere(6, 10)
        self.hits = scene.add_batched_meshes_simple(
            "/hallway/wall_hits",
            vertices,
            faces,
            batched_wxyzs=np.tile([1.0, 0, 0, 0], (HIT_CAPACITY, 1)),
            batched_positions=np.zeros((HIT_CAPACITY, 3)),
            batched_scales=np.zeros(HIT_CAPACITY),
            batched_colors=(230, 40, 40),
            lod="off",
            cast_shadow=False,
            receive_shadow=False,
        )
        self._trail_len = -1
        self._trail_t = -1e9
        self._hits_len = -1
        self._radius = -1.0
        self.status = ""

    def update(self, robot: RobotState) -> None:
        pose = robot.robot
        center = map_to_world(np.array([pose.x, pose.y]), z=0.06)
        self.robot.position = tuple(center)
        self.robot.wxyz = yaw_wxyz(pose.heading_deg)
        if pose.radius != self._radius:
            self._radius = pose.radius
            self.robot.scale = pose.radius * HALLWAY_SCALE
        radius_m = pose.radius * HALLWAY_SCALE
        nose = center + heading_to_world(pose.heading_deg) * radius_m * 1.4
        arrows = np.zeros((2, 2, 3))
        arrows[0] = [center + [0, 0, 0.05], nose + [0, 0, 0.05]]
        command = robot.command
        if command is not None:
            length = radius_m * (1.5 + 0.6 * float(command.speed))
            tip = center + heading_to_world(command.heading_deg) * length
            arrows[1] = [center + [0, 0, 0.08], tip + [0, 0, 0.08]]
        self.arrows.points = arrows.astype(np.float32)

        trail = robot.trail
        # The trail is the biggest array here: redraw it at most 5 times a second of robot time
        # (and at once when it shrank: a reset).
        t = float(robot.t)
        due = t - self._trail_t >= TRAIL_PERIOD_S or t < self._trail_t
        if trail is not None and len(trail) != self._trail_len and (due or len(trail) < 3):
            self._trail_t = t
            self._trail_len = len(trail)
            points = np.asarray(trail, dtype=np.float64).reshape(-1, 2)
            if len(points) > TRAIL_CAPACITY + 1:
                index = np.linspace(0, len(points) - 1, TRAIL_CAPACITY + 1).round().astype(int)
                points = points[index]
            segments = np.zeros((TRAIL_CAPACITY, 2, 3))
            if len(points) >= 2:
                world = map_to_world(points, z=0.02)
                n = len(world) - 1
                segments[:n] = np.stack([world[:-1], world[1:]], axis=1)
                segments[n:] = world[-1]
            self.trail.points = segments.astype(np.float32)

        hits = robot.wall_hits
        count = robot.metrics.wall_hits
        if count != self._hits_len:
            self._hits_len = count
            positions = np.zeros((HIT_CAPACITY, 3), np.float32)
            scales = np.zeros(HIT_CAPACITY, np.float32)
            for i, hit in enumerate(hits[-HIT_CAPACITY:]):
                positions[i] = map_to_world(np.asarray(hit.point), z=0.05)
                scales[i] = 0.05
            self.hits.batched_positions = positions
            self.hits.batched_scales = scales
