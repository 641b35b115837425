"""Is a skeleton a person? Kinect sometimes reports noise skeletons (furniture, reflections).

The checks are on the skeleton's own proportions, so they hold for a sitting person as well as a
standing one: enough tracked joints, a torso of human length, upper arms and forearms of human
length. Each check only looks at joints that are present.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from app.config import BodyConfig
from app.pipeline.skeleton import TRACKED, Joint

_ARM_BONES: tuple[tuple[str, Joint, Joint], ...] = (
    ("left upper arm", Joint.ShoulderLeft, Joint.ElbowLeft),
    ("left forearm", Joint.ElbowLeft, Joint.WristLeft),
    ("right upper arm", Joint.ShoulderRight, Joint.ElbowRight),
    ("right forearm", Joint.ElbowRight, Joint.WristRight),
)


def implausibility(rows: list[list[float]], tracked_count: int, config: BodyConfig) -> str | None:
    """Why this skeleton is not a plausible person, or ``None`` if it is.

    ``rows`` are the joints as Python lists (NaN where absent; the first
    :data:`~app.pipeline.arm.ROW_JOINTS` suffice) and ``tracked_count`` the number
    of joints in state :data:`~app.pipeline.skeleton.TRACKED`.
    """
    if tracked_count < config.min_tracked_joints:
        return f"only {tracked_count} tracked joints (need {config.min_tracked_joints})"
    torso = _distance(rows[Joint.Head], rows[Joint.SpineBase])
    if torso is not None and not config.min_torso_m <= torso <= config.max_torso_m:
        return (
            f"head-to-spine-base {torso:.2f} m outside {config.min_torso_m}..{config.max_torso_m}"
        )
    for name, a, b in _ARM_BONES:
        length = _distance(rows[a], rows[b])
        if length is not None and not config.min_arm_bone_m <= length <= config.max_arm_bone_m:
            return f"{name} {length:.2f} m outside {config.min_arm_bone_m}..{config.max_arm_bone_m}"
    return None


def count_tracked(tracking: list[int]) -> int:
    return tracking.count(TRACKED)


def _distance(a: list[float], b: list[float]) -> float | None:
    d = math.dist(a, b)
    return None if math.isnan(d) else d


_TORSO = (int(Joint.Head), int(Joint.SpineBase))
#: The torso's and the arm bones' first joints, and their second joints.
_BONE_FROM = np.array([_TORSO[0]] + [int(a) for _, a, _ in _ARM_BONES])
_BONE_TO = np.array([_TORSO[1]] + [int(b) for _, _, b in _ARM_BONES])
#: Lengths this close to a limit are judged by :func:`implausibility` itself: numpy's and
#: ``math.dist``'s last bits may differ, and a verdict must not depend on which computed it.
_MARGIN_M = 1e-9


@functools.lru_cache(maxsize=8)
def _clear_bands(
    min_torso_m: float, max_torso_m: float, min_bone_m: float, max_bone_m: float
) -> tuple[float, float, float, float]:
    """The open bands of *squared* torso and arm-bone lengths clearly inside the limits."""
    return (
        (min_torso_m + _MARGIN_M) ** 2,
        (max_torso_m - _MARGIN_M) ** 2,
        (min_bone_m + _MARGIN_M) ** 2,
        (max_bone_m - _MARGIN_M) ** 2,
    )


def implausibilities(
    joints: np.ndarray,
    states: list[list[int]],
    rows: list[list[list[float]]],
    config: BodyConfig,
) -> list[str | None]:
    """:func:`implausibility` for several bodies at once (``(B, J, 3)`` joints, the first
    :data:`~app.pipeline.arm.ROW_JOINTS` or all 25; each body's tracking states; its joints as
    lists), with the same verdicts and reasons.

    All bodies' torso and arm bones are measured in one array pass; a body whose every length
    lies clearly inside its limits (or is missing) and that has enough tracked joints is
    plausible. Any other body is judged by :func:`implausibility`, which words the reason.
    """
    # Coordinate-major (3, B, J), so that the sums below add whole planes; take() costs a
    # third of a fancy index.
    by_coordinate = joints.transpose(2, 0, 1)
    # (3, B, 5) bone offsets, squared in place
    squares = by_coordinate.take(_BONE_FROM, axis=2) - by_coordinate.take(_BONE_TO, axis=2)
    squares *= squares
    # x² + y² + z² in the order numpy's sum over three elements adds them, minus its set-up.
    squared = (squares[0] + squares[1] + squares[2]).tolist()  # NaN: absent
    t_low, t_high, b_low, b_high = _clear_bands(
        config.min_torso_m, config.max_torso_m, config.min_arm_bone_m, config.max_arm_bone_m
    )
    need = config.min_tracked_joints
    verdicts: list[str | None] = []
    for (torso, b1, b2, b3, b4), body_states, body_rows in zip(squared, states, rows, strict=True):
        count = body_states.count(TRACKED)
        # A NaN length (a missing joint) passes, as in implausibility: v != v.
        clear = (
            count >= need
            and (t_low < torso < t_high or torso != torso)
            and (b_low < b1 < b_high or b1 != b1)
            and (b_low < b2 < b_high or b2 != b2)
            and (b_low < b3 < b_high or b3 != b3)
            and (b_low < b4 < b_high or b4 != b4)
        )
        verdicts.append(None if clear else implausibility(body_rows, count, config))
    return verdicts
