"""Tiny unit meshes for batched instances (viser needs vertices and faces, nothing more)."""

from __future__ import annotations

import functools

import numpy as np


@functools.cache
def sphere(rings: int = 8, segments: int = 12) -> tuple[np.ndarray, np.ndarray]:
    """A unit UV sphere: few faces, since a joint is a few pixels on screen."""
    vertices = [(0.0, 0.0, 1.0)]
    for i in range(1, rings):
        phi = np.pi * i / rings
        for j in range(segments):
            theta = 2 * np.pi * j / segments
            vertices.append((np.sin(phi) * np.cos(theta), np.sin(phi) * np.sin(theta), np.cos(phi)))
    vertices.append((0.0, 0.0, -1.0))
    faces = []
    for j in range(segments):
        faces.append((0, 1 + j, 1 + (j + 1) % segments))
    for i in range(rings - 2):
        a0, b0 = 1 + i * segments, 1 + (i + 1) * segments
        for j in range(segments):
            j1 = (j + 1) % segments
            faces.append((a0 + j, b0 + j, b0 + j1))
            faces.append((a0 + j, b0 + j1, a0 + j1))
    last = len(vertices) - 1
    base = 1 + (rings - 2) * segments
    for j in range(segments):
        faces.append((last, base + (j + 1) % segments, base + j))
    return np.array(vertices, np.float32), np.array(faces, np.uint32)


@functools.cache
def cylinder(segments: int = 32) -> tuple[np.ndarray, np.ndarray]:
    """A unit cylinder along z: radius 1, from z = −0.5 to 0.5, capped."""
    angles = 2 * np.pi * np.arange(segments) / segments
    ring = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    bottom = np.concatenate([ring, np.full((segments, 1), -0.5)], axis=1)
    top = np.concatenate([ring, np.full((segments, 1), 0.5)], axis=1)
    vertices = np.concatenate([bottom, top, [[0, 0, -0.5], [0, 0, 0.5]]])
    cb, ct = 2 * segments, 2 * segments + 1
    faces = []
    for j in range(segments):
        j1 = (j + 1) % segments
        faces += [(j, j1, segments + j1), (j, segments + j1, segments + j)]
        faces += [(cb, j1, j), (ct, segments + j, segments + j1)]
    return vertices.astype(np.float32), np.array(faces, np.uint32)


def circle_segments(center: np.ndarray, radius: float, count: int = 64) -> np.ndarray:
    """A circle on the floor plane as ``(count, 2, 3)`` line segments."""
    angles = 2 * np.pi * np.arange(count + 1) / count
    points = center + radius * np.stack(
        [np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=1
    )
    return np.stack([points[:-1], points[1:]], axis=1)


@functools.cache
def box() -> tuple[np.ndarray, np.ndarray]:
    """A unit cube centred on the origin (scale it per axis)."""
    v = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])
    faces = [
        (0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5),  # -x, +x
        (0, 4, 5), (0, 5, 1), (2, 3, 7), (2, 7, 6),  # -y, +y
        (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3),  # -z, +z
    ]  # fmt: skip
    return v.astype(np.float32), np.array(faces, np.uint32)
