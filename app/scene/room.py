"""The room: floor grid, compass marks, the sensor's pose and field of view (Kinect v2 depth)."""

from __future__ import annotations

import math

import numpy as np
import viser
import viser.transforms as tf

from app.scene.coords import SENSOR_HEIGHT_M, camera_to_world, sensor_rotation

#: Kinect v2 depth camera: 70.6° × 60° field of view, 512 × 424 pixels, 0.5-4.5 m range.
FOV_H_DEG = 70.6
FOV_V_DEG = 60.0
ASPECT = 512 / 424
RANGE_M = 4.5


class RoomLayer:
    """Static nodes, except the sensor's yaw, which the config can change live."""

    def __init__(self, server: viser.ViserServer) -> None:
        scene = server.scene
        self.grid = scene.add_grid(
            "/room/floor",
            width=16.0,
            height=16.0,
            plane="xy",
            cell_size=0.5,
            section_size=1.0,
            position=(0.0, -2.0, 0.0),
            cell_color=(215, 215, 215),
            section_color=(170, 170, 170),
        )
        self.sensor = scene.add_camera_frustum(
            "/room/sensor",
            fov=math.radians(FOV_V_DEG),
            aspect=ASPECT,
            scale=0.3,
            color=(40, 40, 40),
            position=(0.0, 0.0, SENSOR_HEIGHT_M),
        )
        self.sensor_body = scene.add_box(
            "/room/sensor/body", dimensions=(0.25, 0.07, 0.07), color=(30, 30, 30)
        )
        self.fov = scene.add_line_segments(
            "/room/fov",
            np.zeros((3, 2, 3)),
            (120, 120, 120),
            thickness=0.015,
        )
        self.sensor_label = scene.add_label(
            "/room/sensor_label",
            "Kinect (facing south)",
            position=(0.0, 0.3, SENSOR_HEIGHT_M + 0.25),
            font_screen_scale=0.8,
        )
        for text, pos in (("N", (0.0, 1.0)), ("S", (0.0, -4.6))):
            scene.add_label(
                f"/room/compass_{text}",
                text,
                position=(pos[0], pos[1], 0.02),
                font_screen_scale=1.2,
                anchor="center-center",
            )
        self.yaw = math.nan
        self.set_yaw(0.0)

    def set_yaw(self, yaw_deg: float) -> None:
        if yaw_deg == self.yaw:
            return
        self.yaw = yaw_deg
        self.sensor.wxyz = tf.SO3.from_matrix(sensor_rotation(yaw_deg)).wxyz
        # The horizontal field of view on the floor: two edges and the far arc's chord.
        half = math.radians(FOV_H_DEG / 2)
        edges = [
            np.array([RANGE_M * math.sin(a), -SENSOR_HEIGHT_M, RANGE_M * math.cos(a)])
            for a in (-half, half)
        ]
        foot = camera_to_world(np.array([0.0, -SENSOR_HEIGHT_M, 0.0]), yaw_deg)
        left, right = (camera_to_world(e, yaw_deg) for e in edges)
        fov = np.array([[foot, left], [foot, right], [left, right]]) + [0, 0, 0.004]
        self.fov.points = fov.astype(np.float32)
        facing = "south" if yaw_deg % 360 == 0 else f"yaw {yaw_deg:.0f}°"
        self.sensor_label.text = f"Kinect ({facing})"
