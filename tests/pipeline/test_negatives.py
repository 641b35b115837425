"""Everyday movements that bring the hands to shoulder height without pointing.

The paper's criterion fires on several of them; the robust preset must not, and must still catch
a real pointing gesture made the same way with the same noise.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

from app.config import preset_config
from app.pipeline.recognizer import Recognizer
from app.pipeline.skeleton import Body, Frame
from tests.poses import HEAD_Y, hold_sequence, skeleton

RATE = 30.0
NOISE_M = 0.006


def clapping(t: float) -> Body:
    # Hands meet 0.35 m in front of the chest, just under shoulder height, twice a second.
    gap = 0.12 + 0.12 * math.cos(2 * math.pi * 2.0 * t)
    return skeleton(
        arms={
            "right": ((0.12, -0.18, -0.12), (-0.18 + gap / 2, -0.05, -0.35)),
            "left": ((-0.12, -0.18, -0.12), (0.18 - gap / 2, -0.05, -0.35)),
        }
    )


def waving_horizontally(t: float) -> Body:
    # A straight arm at shoulder height swept side to side, one full sweep per second.
    heading = 90.0 + 60.0 * math.sin(2 * math.pi * 1.0 * t)
    return skeleton(right=(heading, 90.0), left_hand_y=HEAD_Y - 0.6)


def pushing(t: float) -> Body:
    # Both arms straight out forward at shoulder height, as against a door.
    return skeleton(right=(0.0, 90.0), left=(0.0, 90.0))


def pulling(t: float) -> Body:
    # Both arms reach forward and draw back, elbows bending, once every 1.5 s.
    reach = 0.45 + 0.15 * math.cos(2 * math.pi * t / 1.5)
    return skeleton(
        arms={
            "right": ((0.05, -0.15, -0.2), (0.0, -0.02, -reach)),
            "left": ((-0.05, -0.15, -0.2), (0.0, -0.02, -reach)),
        }
    )


def carrying_box(t: float) -> Body:
    # A box held against the chest: forearms level at shoulder height, elbows bent.
    return skeleton(
        arms={
            "right": ((0.06, -0.25, -0.05), (0.02, -0.08, -0.30)),
            "left": ((-0.06, -0.25, -0.05), (-0.02, -0.08, -0.30)),
        }
    )


def reading_book(t: float) -> Body:
    # A book held up in front of the face, elbows down and in.
    return skeleton(
        arms={
            "right": ((0.0, -0.26, -0.08), (-0.10, 0.05, -0.30)),
            "left": ((0.0, -0.26, -0.08), (0.10, 0.05, -0.30)),
        }
    )


def boxing(t: float) -> Body:
    # Alternate straight punches forward, 0.3 s out and back each.
    phase = (t % 0.6) / 0.6
    out = math.sin(math.pi * (phase * 2 % 1.0))
    right_reach = 0.2 + 0.4 * out if phase < 0.5 else 0.2
    left_reach = 0.2 + 0.4 * out if phase >= 0.5 else 0.2
    return skeleton(
        arms={
            "right": ((0.08, -0.12, -min(right_reach, 0.27)), (0.0, 0.0, -right_reach)),
            "left": ((-0.08, -0.12, -min(left_reach, 0.27)), (0.0, 0.0, -left_reach)),
        }
    )


EVERYDAY: dict[str, Callable[[float], Body]] = {
    "clapping": clapping,
    "waving": waving_horizontally,
    "pushing": pushing,
    "pulling": pulling,
    "carrying": carrying_box,
    "reading": reading_book,
    "boxing": boxing,
}


def noisy(frames: list[Frame], seed: int) -> list[Frame]:
    rng = np.random.default_rng(seed)
    return [
        Frame(
            f.t,
            tuple(
                Body(b.id, b.joints + rng.normal(0.0, NOISE_M, b.joints.shape), b.tracking)
                for b in f.bodies
            ),
        )
        for f in frames
    ]


def pointing_starts(frames: list[Frame], preset: str) -> int:
    rec = Recognizer(preset_config(preset))
    return sum(e["type"] == "pointing_started" for frame in frames for e in rec.process(frame))


@pytest.mark.parametrize("action", EVERYDAY)
def test_robust_rejects_everyday_action(action: str) -> None:
    frames = noisy(hold_sequence(EVERYDAY[action], 20.0), seed=1)
    assert pointing_starts(frames, "robust") == 0


def test_paper_criterion_is_fooled_by_everyday_actions() -> None:
    fooled = {
        name: pointing_starts(noisy(hold_sequence(motion, 20.0), seed=1), "paper")
        for name, motion in EVERYDAY.items()
    }
    # Every one of them keeps a hand within 13 cm of shoulder height for over a second.
    assert all(count >= 1 for count in fooled.values()), fooled


@pytest.mark.parametrize("heading", [0.0, 45.0, 90.0, 270.0, 315.0])
def test_robust_still_catches_noisy_pointing(heading: float) -> None:
    def make(t: float) -> Body:
        arm = (heading, 90.0) if t >= 0.5 else (None, 0.0)
        return skeleton(right=arm, left_hand_y=HEAD_Y)

    frames = noisy(hold_sequence(make, 3.0), seed=2)
    rec = Recognizer(preset_config("robust"))
    started = [e for f in frames for e in rec.process(f) if e["type"] == "pointing_started"]
    assert len(started) == 1
    error = abs((started[0]["heading_deg"] - heading + 180) % 360 - 180)
    assert error < 1.5
    # The filter delays band entry by a frame or two at most; the hold itself is exact.
    assert started[0]["detection_s"] == pytest.approx(1.0, abs=1e-6)
    assert 1.5 <= started[0]["t"] <= 1.5 + 3 / RATE


def test_handshake_is_not_pointing() -> None:
    # Two people side by side reach for each other: both hands meet at x = 0.30 m.
    def make(t: float) -> tuple[Body, ...]:
        return (
            skeleton("a", x=-0.5, right=(90.0, 90.0), left_hand_y=HEAD_Y - 0.6),
            skeleton("b", x=1.12, left=(270.0, 90.0), right_hand_y=HEAD_Y - 0.6),
        )

    frames = noisy([Frame(k / RATE, make(k / RATE)) for k in range(90)], seed=3)
    a_hand = frames[0].bodies[0].joint("HandRight")
    b_hand = frames[0].bodies[1].joint("HandLeft")
    assert float(np.linalg.norm(a_hand - b_hand)) < 0.05
    assert pointing_starts(frames, "robust") == 0
    assert pointing_starts(frames, "paper") == 1
    # The same reach with nobody there is a pointing gesture.
    alone = [Frame(f.t, f.bodies[:1]) for f in frames]
    assert pointing_starts(alone, "robust") == 1


def test_only_people_count_for_contact() -> None:
    """A noise skeleton in view changes nothing: the handshake is still vetoed, and a hand
    reaching into the noise skeleton (which is not a person) is not a contact."""

    def ghost(x: float, **pose) -> Body:
        body = skeleton("ghost", x=x, **pose)
        joints = body.joints.copy()
        joints[3, 1] += 1.0  # the head 1 m too high: a 1.7 m torso, not a person
        return Body("ghost", joints, body.tracking)

    def handshake(t: float) -> tuple[Body, ...]:
        return (
            ghost(-2.5),
            skeleton("a", x=-0.5, right=(90.0, 90.0), left_hand_y=HEAD_Y - 0.6),
            skeleton("b", x=1.12, left=(270.0, 90.0), right_hand_y=HEAD_Y - 0.6),
        )

    frames = noisy([Frame(k / RATE, handshake(k / RATE)) for k in range(90)], seed=3)
    assert pointing_starts(frames, "robust") == 0

    def reach_into_ghost(t: float) -> tuple[Body, ...]:
        return (
            skeleton("a", x=-0.5, right=(90.0, 90.0), left_hand_y=HEAD_Y - 0.6),
            ghost(1.12, left=(270.0, 90.0), right_hand_y=HEAD_Y - 0.6),  # b's pose
        )

    frames = noisy([Frame(k / RATE, reach_into_ghost(k / RATE)) for k in range(90)], seed=3)
    hand = frames[0].bodies[0].joint("HandRight")
    nearest = min(float(np.linalg.norm(hand - joint)) for joint in frames[0].bodies[1].joints)
    assert nearest < 0.05  # well within the contact distance of the ghost's hand
    assert pointing_starts(frames, "robust") == 1
