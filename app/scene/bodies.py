"""The people in 3D: joints, bones, the detector's hand band, the pointing ray and its floor hit.

Every body shares three nodes: one batched sphere mesh for all joints, one line-segments node
for all bones, one batched cylinder mesh for the bands. They have a fixed capacity
(:data:`MAX_BODIES` bodies); unused instances are scaled to zero and unused bones collapse to a
point, so a person entering or leaving view changes array contents, never the node set.

Colours say what the recognizer thinks: the operator orange, other people blue, skeletons judged
to be sensor noise red (and translucent), joints the sensor only inferred dimmed. A hand inside
its shoulder band turns green; the band itself is grey when idle, amber while the pose is held
and green once the gesture is recognised, so one can see why a gesture does or does not trigger.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import viser

from app.config import PointbotConfig
from app.pipeline.recognizer import BodyView, RecognizerState
from app.pipeline.skeleton import BONES, INFERRED, NUM_JOINTS, Joint
from app.scene.coords import camera_to_world
from app.scene.meshes import cylinder, sphere

MAX_BODIES = 8
"""Bodies drawn at once; more are counted in the status panel but not drawn."""

JOINT_RADIUS_M = 0.035
HEAD_RADIUS_M = 0.085
BAND_RADIUS_M = 0.35
RAY_LENGTH_M = 4.0
MAX_RAY_M = 8.0

OPERATOR = np.array([255, 140, 0], np.uint8)
PERSON = np.array([70, 150, 255], np.uint8)
REJECTED = np.array([220, 50, 50], np.uint8)
IN_BAND = np.array([40, 200, 90], np.uint8)
BAND_COLORS = {
    "idle": np.array([150, 160, 175], np.uint8),
    "holding": np.array([255, 190, 40], np.uint8),
    "pointing": np.array([40, 200, 90], np.uint8),
}
RAY_COLOR = np.array([255, 60, 160], np.uint8)
RAY_OTHER = np.array([150, 120, 160], np.uint8)

_BONE_A = np.array([int(a) for a, _ in BONES])
_BONE_B = np.array([int(b) for _, b in BONES])
_SIDE_JOINTS = {
    "left": (Joint.ShoulderLeft, Joint.ElbowLeft, Joint.HandLeft),
    "right": (Joint.ShoulderRight, Joint.ElbowRight, Joint.HandRight),
}


@dataclass(frozen=True, slots=True)
class Ray:
    """A pointing ray in world coordinates: from ``start`` through the hand to ``end``."""

    start: np.ndarray
    end: np.ndarray
    floor: np.ndarray
    hits_floor: bool


def pointing_ray(view: BodyView, config: PointbotConfig) -> Ray | None:
    """The ray of a body's live gesture as the configured ray method draws it, or None."""
    if view.gesture is None:
        return None
    shoulder, elbow, hand = _SIDE_JOINTS[view.gesture.arm]
    method = config.detection.ray_method
    origin_joint = {"shoulder-hand": shoulder, "head-hand": Joint.Head, "elbow-hand": elbow}[method]
    world = camera_to_world(view.joints[[int(origin_joint), int(hand)]], config.sensor.yaw_deg)
    start, through = world[0], world[1]
    direction = through - start
    length = float(np.linalg.norm(direction))
    if not math.isfinite(length) or length < 1e-6:
        return None
    direction /= length
    if direction[2] < -0.02:
        distance = min(-start[2] / direction[2], MAX_RAY_M)
        end = start + direction * distance
        hits = end[2] <= 1e-6
    else:
        end = start + direction * RAY_LENGTH_M
        hits = False
    floor = np.array([end[0], end[1], 0.005])
    return Ray(start, end, floor, bool(hits))


class BodiesLayer:
    """Creates the body nodes once and redraws them from each snapshot."""

    def __init__(self, server: viser.ViserServer) -> None:
        n_joints = MAX_BODIES * NUM_JOINTS
        self._n_bones = MAX_BODIES * len(BONES)
        vertices, faces = sphere()
        self.joints = server.scene.add_batched_meshes_simple(
            "/people/joints",
            vertices,
            faces,
            batched_wxyzs=np.tile([1.0, 0.0, 0.0, 0.0], (n_joints, 1)),
            batched_positions=np.zeros((n_joints, 3)),
            batched_scales=np.zeros(n_joints),
            batched_colors=np.tile(PERSON, (n_joints, 1)),
            lod="off",
            cast_shadow=False,
            receive_shadow=False,
        )
        self.bones = server.scene.add_line_segments(
            "/people/bones",
            np.zeros((self._n_bones, 2, 3)),
            np.tile(PERSON, (self._n_bones, 2, 1)),
            thickness=0.02,
        )
        cyl_v, cyl_f = cylinder()
        n_bands = MAX_BODIES * 2
        self.bands = server.scene.add_batched_meshes_simple(
            "/people/bands",
            cyl_v,
            cyl_f,
            batched_wxyzs=np.tile([1.0, 0.0, 0.0, 0.0], (n_bands, 1)),
            batched_positions=np.zeros((n_bands, 3)),
            batched_scales=np.zeros((n_bands, 3)),
            batched_colors=np.tile(BAND_COLORS["idle"], (n_bands, 1)),
            opacity=0.18,
            lod="off",
            side="double",
            cast_shadow=False,
            receive_shadow=False,
        )
        self.rays = server.scene.add_line_segments(
            "/people/rays",
            np.zeros((MAX_BODIES, 2, 3)),
            np.tile(RAY_COLOR, (MAX_BODIES, 2, 1)),
            thickness=0.025,
        )
        self.hits = server.scene.add_batched_meshes_simple(
            "/people/floor_hits",
            cyl_v,
            cyl_f,
            batched_wxyzs=np.tile([1.0, 0.0, 0.0, 0.0], (MAX_BODIES, 1)),
            batched_positions=np.zeros((MAX_BODIES, 3)),
            batched_scales=np.zeros((MAX_BODIES, 3)),
            batched_colors=np.tile(RAY_COLOR, (MAX_BODIES, 1)),
            lod="off",
            cast_shadow=False,
            receive_shadow=False,
        )
        self.labels = [
            server.scene.add_label(
                f"/people/label_{i}",
                "",
                position=(0.0, 0.0, 0.0),
                visible=False,
                font_screen_scale=0.8,
            )
            for i in range(MAX_BODIES)
        ]
        self._label_text = [""] * MAX_BODIES
        self._label_visible = [False] * MAX_BODIES
        self._cache: dict[str, np.ndarray] = {}
        self.drawn = 0
        self.hidden = 0
        self.last_rays: list[Ray] = []

    def update(self, state: RecognizerState, config: PointbotConfig) -> None:
        views = [b for b in state.bodies if not b.stale] or list(state.bodies)
        views.sort(key=lambda b: (not b.is_operator, b.rejected is not None, b.id))
        self.hidden = max(0, len(views) - MAX_BODIES)
        views = views[:MAX_BODIES]
        self.drawn = len(views)
        yaw = config.sensor.yaw_deg
        tol = config.detection.tolerance_m

        n_joints = MAX_BODIES * NUM_JOINTS
        positions = np.zeros((n_joints, 3), np.float32)
        scales = np.zeros(n_joints, np.float32)
        colors = np.tile(PERSON, (n_joints, 1))
        bones = np.zeros((self._n_bones, 2, 3), np.float32)
        bone_colors = np.tile(PERSON, (self._n_bones, 2, 1))
        n_bands = MAX_BODIES * 2
        band_pos = np.zeros((n_bands, 3), np.float32)
        band_scale = np.zeros((n_bands, 3), np.float32)
        band_colors = np.tile(BAND_COLORS["idle"], (n_bands, 1))
        rays = np.zeros((MAX_BODIES, 2, 3), np.float32)
        ray_colors = np.tile(RAY_COLOR, (MAX_BODIES, 2, 1))
        hit_pos = np.zeros((MAX_BODIES, 3), np.float32)
        hit_scale = np.zeros((MAX_BODIES, 3), np.float32)
        hit_colors = np.tile(RAY_COLOR, (MAX_BODIES, 1))
        self.last_rays = []

        for i, view in enumerate(views):
            world = camera_to_world(view.joints, yaw)
            present = np.asarray(np.isfinite(world).all(axis=1), dtype=bool)
            base = i * NUM_JOINTS
            color = (
                REJECTED if view.rejected is not None else OPERATOR if view.is_operator else PERSON
            )
            body_colors = np.tile(color, (NUM_JOINTS, 1))
            for side, (shoulder, _, hand) in _SIDE_JOINTS.items():
                sy = view.joints[int(shoulder), 1]
                hy = view.joints[int(hand), 1]
                if math.isfinite(sy) and math.isfinite(hy) and abs(hy - sy) <= tol:
                    body_colors[int(hand)] = IN_BAND
                if view.rejected is None and math.isfinite(world[int(shoulder), 2]):
                    b = i * 2 + (0 if side == "left" else 1)
                    band_pos[b] = world[int(shoulder)]
                    band_scale[b] = (BAND_RADIUS_M, BAND_RADIUS_M, 2 * tol)
                    band_colors[b] = BAND_COLORS.get(view.phase, BAND_COLORS["idle"])
            world_safe = np.where(present[:, None], world, 0.0)
            positions[base : base + NUM_JOINTS] = world_safe
            radius = np.full(NUM_JOINTS, JOINT_RADIUS_M, np.float32)
            radius[int(Joint.Head)] = HEAD_RADIUS_M
            scales[base : base + NUM_JOINTS] = np.where(present, radius, 0.0)
            dim = view.tracking == INFERRED
            # Inferred joints are dimmed: mixed towards the floor's grey (an opaque material
            # keeps viser's per-instance culling and sorting simple).
            body_colors[dim] = _dimmed(body_colors[dim])
            colors[base : base + NUM_JOINTS] = body_colors
            bone_ok = present[_BONE_A] & present[_BONE_B]
            seg = np.stack([world_safe[_BONE_A], world_safe[_BONE_B]], axis=1)
            bones[i * len(BONES) : (i + 1) * len(BONES)] = np.where(
                bone_ok[:, None, None], seg, 0.0
            )
            inferred_bone = dim[_BONE_A] | dim[_BONE_B]
            shade = np.where(inferred_bone[:, None], _dimmed(color[None, :])[0], color)
            bone_colors[i * len(BONES) : (i + 1) * len(BONES)] = shade[:, None, :]

            ray = pointing_ray(view, config)
            if ray is not None:
                self.last_rays.append(ray)
                rays[i] = (ray.start, ray.end)
                ray_colors[i] = RAY_COLOR if view.is_operator else RAY_OTHER
                hit_pos[i] = ray.floor
                r = 0.12 if ray.hits_floor else 0.07
                hit_scale[i] = (r, r, 0.01)
                hit_colors[i] = RAY_COLOR if view.is_operator else RAY_OTHER

            head = world[int(Joint.Head)]
            if np.isfinite(head).all():
                text = _label(view)
                if self._label_text[i] != text:
                    self.labels[i].text = text
                    self._label_text[i] = text
                self.labels[i].position = (float(head[0]), float(head[1]), float(head[2]) + 0.22)
                self._show_label(i, True)
            else:
                self._show_label(i, False)
        for i in range(len(views), MAX_BODIES):
            self._show_label(i, False)

        self._set(self.joints, "batched_positions", positions)
        self._set(self.joints, "batched_scales", scales)
        self._set(self.joints, "batched_colors", colors)
        self._set(self.bones, "points", bones)
        self._set(self.bones, "colors", bone_colors)
        self._set(self.bands, "batched_positions", band_pos)
        self._set(self.bands, "batched_scales", band_scale)
        self._set(self.bands, "batched_colors", band_colors)
        self._set(self.rays, "points", rays)
        self._set(self.rays, "colors", ray_colors)
        self._set(self.hits, "batched_positions", hit_pos)
        self._set(self.hits, "batched_scales", hit_scale)
        self._set(self.hits, "batched_colors", hit_colors)

    def _show_label(self, i: int, visible: bool) -> None:
        if self._label_visible[i] != visible:
            self.labels[i].visible = visible
            self._label_visible[i] = visible

    def _set(self, handle: object, attribute: str, value: np.ndarray) -> None:
        """Assigns a property only when it changed (each assignment is a message to browsers)."""
        key = f"{id(handle)}.{attribute}"
        previous = self._cache.get(key)
        if (
            previous is not None
            and previous.shape == value.shape
            and np.array_equal(previous, value)
        ):
            return
        self._cache[key] = value
        setattr(handle, attribute, value)


def _dimmed(colors: np.ndarray) -> np.ndarray:
    """Colours faded 65 % of the way to light grey: what the sensor only guessed."""
    return (colors.astype(np.float32) * 0.35 + 200 * 0.65).astype(np.uint8)


def _label(view: BodyView) -> str:
    if view.rejected is not None:
        reason = view.rejected if len(view.rejected) <= 32 else view.rejected[:31] + "…"
        return f"{view.id}: noise ({reason})"
    role = "operator" if view.is_operator else view.id
    if view.phase == "holding":
        return f"{role}: holding {view.hold_progress:.0%}"
    if view.phase == "pointing" and view.gesture is not None:
        g = view.gesture
        return f"{role}: {g.compass} {g.heading_deg:.0f}°"
    return role
