"""The top-view 2D map of the paper's Figure 3, drawn live on the floor beside the person.

Heights are dropped: the operator's shoulders and hands appear in the X–Z plane (as the map's
east and north), centred on the shoulders' midpoint and enlarged, with the pointing vector P
(equation 1) from the pointing shoulder on a compass rose.
"""

from __future__ import annotations

import math

import numpy as np
import viser

from app.config import PointbotConfig
from app.pipeline.recognizer import RecognizerState
from app.pipeline.skeleton import Joint
from app.scene.coords import TOPVIEW_CENTER, TOPVIEW_RADIUS_M, camera_to_world
from app.scene.meshes import circle_segments, sphere

#: How much the diagram enlarges the body (1 m of the person = this many metres of diagram).
ZOOM = 1.6
_POINTS = (Joint.ShoulderLeft, Joint.ShoulderRight, Joint.HandLeft, Joint.HandRight)
_COLORS = np.array([[90, 90, 90], [90, 90, 90], [70, 150, 255], [70, 150, 255]], np.uint8)
POINTING = np.array([255, 60, 160], np.uint8)
TITLE = "top view (paper Fig. 3)"


class TopViewLayer:
    def __init__(self, server: viser.ViserServer) -> None:
        scene = server.scene
        c, r = TOPVIEW_CENTER, TOPVIEW_RADIUS_M
        ticks = []
        for k in range(8):
            a = math.radians(k * 45)
            d = np.array([math.sin(a), math.cos(a), 0.0])
            inner = 0.9 if k % 2 else 0.8
            ticks.append([c + d * r * inner, c + d * r])
        rose = np.concatenate([circle_segments(c, r), np.array(ticks)])
        self.rose = scene.add_line_segments("/topview/rose", rose, (120, 120, 120), thickness=0.012)
        for k, name in enumerate(("N", "NE", "E", "SE", "S", "SW", "W", "NW")):
            a = math.radians(k * 45)
            pos = c + np.array([math.sin(a), math.cos(a), 0.0]) * (r + 0.18)
            scene.add_label(
                f"/topview/compass_{name}",
                name,
                position=tuple(pos),
                font_screen_scale=0.9 if len(name) == 1 else 0.7,
                anchor="center-center",
            )
        vertices, faces = sphere(6, 10)
        self.points = scene.add_batched_meshes_simple(
            "/topview/joints",
            vertices,
            faces,
            batched_wxyzs=np.tile([1.0, 0, 0, 0], (4, 1)),
            batched_positions=np.tile(c, (4, 1)),
            batched_scales=np.zeros(4),
            batched_colors=_COLORS,
            lod="off",
            cast_shadow=False,
            receive_shadow=False,
        )
        # Bones in the top view: shoulder line, each shoulder->hand line, then the vector P.
        self.lines = scene.add_line_segments(
            "/topview/lines",
            np.zeros((4, 2, 3)),
            np.zeros((4, 2, 3), np.uint8),
            thickness=0.02,
        )
        # One label of two lines: separate labels overlap when the floor is seen at a grazing
        # angle.
        self.readout = scene.add_label(
            "/topview/readout",
            TITLE,
            position=tuple(c + np.array([0.0, -r - 0.42, 0.0])),
            font_screen_scale=0.8,
            anchor="center-center",
        )
        self._text = TITLE
        self.direction: tuple[float, float] | None = None

    def update(self, state: RecognizerState, config: PointbotConfig) -> None:
        c, r = TOPVIEW_CENTER, TOPVIEW_RADIUS_M
        body = next((b for b in state.bodies if b.is_operator), None)
        if body is None:
            body = next((b for b in state.bodies if b.rejected is None and not b.stale), None)
        if body is None:
            self.points.batched_scales = np.zeros(4, np.float32)
            self.lines.points = np.zeros((4, 2, 3), np.float32)
            self._set_text("no one in view")
            self.direction = None
            return
        world = camera_to_world(body.joints[[int(j) for j in _POINTS]], config.sensor.yaw_deg)
        if not np.isfinite(world).all():
            return
        mid = (world[0] + world[1]) / 2
        flat = (world - mid) * [ZOOM, ZOOM, 0.0] + c + [0, 0, 0.01]
        colors = _COLORS.copy()
        lines = np.array([[flat[0], flat[1]], [flat[0], flat[2]], [flat[1], flat[3]],
                          [flat[0], flat[0]]])  # fmt: skip
        line_colors = np.full((4, 2, 3), 90, np.uint8)
        gesture = body.gesture
        if gesture is not None:
            side = 0 if gesture.arm == "left" else 1
            colors[2 + side] = POINTING
            px, pz = gesture.direction
            # P is a top-view camera-space vector (x, z); in the map it is (east, north).
            p = camera_to_world(np.array([px, -0.9, pz]), config.sensor.yaw_deg) - camera_to_world(
                np.zeros(3) + [0.0, -0.9, 0.0], config.sensor.yaw_deg
            )
            p[2] = 0.0
            start = flat[side]
            lines[3] = [start, start + p * r * 0.95]
            line_colors[3] = POINTING
            line_colors[1 + side] = POINTING
            self.direction = (float(px), float(pz))
            self._set_text(
                f"P = ({px:+.2f}, {pz:+.2f})  heading {gesture.heading_deg:.0f}° "
                f"{gesture.compass}  speed {gesture.speed:.2f} px/s"
            )
        else:
            self.direction = None
            self._set_text(f"{body.id}: {body.phase}")
        self.points.batched_positions = flat
        self.points.batched_scales = np.full(4, 0.05)
        self.points.batched_colors = colors
        self.lines.points = lines
        self.lines.colors = line_colors

    def _set_text(self, text: str) -> None:
        text = f"{TITLE}\n{text}"
        if text != self._text:
            self.readout.text = text
            self._text = text
