"""Exact, hand-placed skeletons for recognizer tests (no noise, no filtering artefacts).

A person stands facing the sensor (facing north in the paper's pose) at ``(x, z)`` in camera
space. Arms are straight lines from the shoulder, so every angle and height is known exactly.
"""

from __future__ import annotations

import math

import numpy as np

from app.pipeline.skeleton import NUM_JOINTS, Body, Frame, Joint

SHOULDER_Y = 1.40
HEAD_Y = 1.65
HALF_SHOULDER = 0.18
UPPER_ARM, FOREARM, HAND = 0.28, 0.26, 0.08


def heading_vector(heading_deg: float) -> tuple[float, float]:
    """Camera top-view (x, z) of a map heading in the paper's pose: north −Z, east +X."""
    r = math.radians(heading_deg)
    return math.sin(r), -math.cos(r)


def arm_points(
    shoulder: np.ndarray, heading_deg: float | None, elevation_deg: float
) -> list[np.ndarray]:
    """Elbow, wrist, hand of a straight arm pointing at a heading, raised by ``elevation_deg``
    from hanging down (90 = horizontal). ``heading_deg=None`` hangs the arm straight down."""
    if heading_deg is None:
        d = np.array([0.0, -1.0, 0.0])
    else:
        hx, hz = heading_vector(heading_deg)
        a = math.radians(elevation_deg - 90.0)
        d = np.array([hx * math.cos(a), math.sin(a), hz * math.cos(a)])
    elbow = shoulder + UPPER_ARM * d
    fd = d
    wrist = elbow + FOREARM * fd
    hand = wrist + HAND * fd
    return [elbow, wrist, hand]


def skeleton(
    body_id: str = "1",
    x: float = 0.0,
    z: float = 2.0,
    right: tuple[float | None, float] = (None, 0.0),
    left: tuple[float | None, float] = (None, 0.0),
    left_hand_y: float | None = None,
    right_hand_y: float | None = None,
    y_offset: float = 0.0,
    arms: dict[str, tuple[tuple[float, float, float], tuple[float, float, float]]] | None = None,
) -> Body:
    """A person facing the sensor; ``right``/``left`` are (heading_deg or None, elevation_deg).

    ``left_hand_y`` / ``right_hand_y`` place that hand (arm straight, forward) at an exact
    height, for the speed hand. ``arms`` places an arm's elbow and hand freely (offsets from
    its shoulder).
    """
    j = np.full((NUM_JOINTS, 3), np.nan)
    base = np.array([x, y_offset, z])

    def at(dx: float, y: float, dz: float = 0.0) -> np.ndarray:
        return base + np.array([dx, y, dz])

    j[Joint.SpineBase] = at(0, 0.95)
    j[Joint.SpineMid] = at(0, 1.20)
    j[Joint.SpineShoulder] = at(0, SHOULDER_Y + 0.02)
    j[Joint.Neck] = at(0, 1.50)
    j[Joint.Head] = at(0, HEAD_Y)
    # Facing the sensor (north): the person's right is east, +X.
    j[Joint.ShoulderRight] = at(HALF_SHOULDER, SHOULDER_Y)
    j[Joint.ShoulderLeft] = at(-HALF_SHOULDER, SHOULDER_Y)
    for side, spec, hand_y in (("Right", right, right_hand_y), ("Left", left, left_hand_y)):
        shoulder = j[Joint[f"Shoulder{side}"]]
        if arms and side.lower() in arms:
            # Free placement: (elbow, hand) offsets from the shoulder; the wrist sits just
            # before the hand.
            elbow_offset, hand_offset = (np.array(p, dtype=float) for p in arms[side.lower()])
            elbow, hand = shoulder + elbow_offset, shoulder + hand_offset
            wrist = hand + (elbow - hand) * (HAND / (FOREARM + HAND))
        elif hand_y is not None:
            # The speed hand: raised in front of the body (north, −Z) to an exact height with the
            # elbow bent, as people hold it (a straight arm raised forward would be a second
            # pointing arm under the elevation criterion).
            elbow, wrist, hand = speed_arm_points(shoulder, hand_y)
        else:
            elbow, wrist, hand = arm_points(shoulder, spec[0], spec[1])
        j[Joint[f"Elbow{side}"]], j[Joint[f"Wrist{side}"]], j[Joint[f"Hand{side}"]] = (
            elbow,
            wrist,
            hand,
        )
        j[Joint[f"HandTip{side}"]] = hand + (hand - wrist) * 0.5
        j[Joint[f"Thumb{side}"]] = hand + np.array([0.0, 0.02, 0.0])
    for side, sx in (("Right", 0.1), ("Left", -0.1)):
        j[Joint[f"Hip{side}"]] = at(sx, 0.92)
        j[Joint[f"Knee{side}"]] = at(sx, 0.50)
        j[Joint[f"Ankle{side}"]] = at(sx, 0.08)
        j[Joint[f"Foot{side}"]] = at(sx, 0.03, -0.1)
    return Body.from_arrays(body_id, j)


def speed_arm_points(shoulder: np.ndarray, hand_y: float) -> list[np.ndarray]:
    """Elbow, wrist, hand of a bent arm whose hand is 0.25 m in front of the shoulder at
    ``hand_y`` (clamped to what the arm reaches), the elbow below the shoulder→hand line."""
    forearm = FOREARM + HAND
    forward = 0.25
    dy = hand_y - shoulder[1]
    limit = math.sqrt(max(0.0, (0.98 * (UPPER_ARM + forearm)) ** 2 - forward**2))
    dy = max(-limit, min(limit, dy))
    hand = shoulder + np.array([0.0, dy, -forward])
    d = float(np.linalg.norm(hand - shoulder))
    u = (hand - shoulder) / d
    # The perpendicular to u in the arm's vertical plane, pointing down.
    n = np.array([0.0, -1.0, 0.0]) - u * (-u[1])
    n = n / np.linalg.norm(n)
    a = (UPPER_ARM**2 - forearm**2 + d * d) / (2 * d)
    h = math.sqrt(max(0.0, UPPER_ARM**2 - a * a))
    elbow = shoulder + a * u + h * n
    wrist = hand + (elbow - hand) * (HAND / forearm)
    return [elbow, wrist, hand]


def frames(bodies_at: list[tuple[float, list[Body]]]) -> list[Frame]:
    return [Frame(t, tuple(bodies)) for t, bodies in bodies_at]


def hold_sequence(make_body, seconds: float, rate_hz: float = 30.0, t0: float = 0.0) -> list[Frame]:
    """``make_body(t)`` sampled at ``rate_hz`` for ``seconds``: frames at exact k / rate."""
    n = round(seconds * rate_hz)
    return [Frame(t0 + k / rate_hz, (make_body(t0 + k / rate_hz),)) for k in range(n)]


ARM_LENGTH = UPPER_ARM + FOREARM + HAND


def elevation_for_dy(dy: float) -> float:
    """Elevation (deg from hanging) putting a straight arm's hand ``dy`` above its shoulder."""
    return 90.0 + math.degrees(math.asin(dy / ARM_LENGTH))
