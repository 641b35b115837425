"""Does a hand touch another person? One array operation per step, for every candidate hand.

A handshake or handing something over looks like pointing (a hand out at shoulder height), so the
recognizer rejects a hand that lies within a contact distance of another plausible body. With
several people in view this is the check that grows with the crowd: every candidate hand against
every joint of every other body.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import cast

import numpy as np


def hands_touching(
    joints: Sequence[np.ndarray] | np.ndarray,
    owners: Sequence[int],
    hands: Sequence[int],
    distance_m: float,
) -> list[bool]:
    """For each candidate hand (body ``owners[k]``, joint ``hands[k]``): is it within
    ``distance_m`` of any joint of any *other* body in ``joints`` (``(25, 3)`` arrays, or all
    of them as one ``(N, 25, 3)`` array)? Absent (NaN) joints touch nothing."""
    stacked = np.asarray(joints)  # (N, 25, 3)
    points = stacked[owners, hands]  # (M, 3)
    offsets = stacked[None] - points[:, None, None]  # (M, N, 25, 3)
    squares = offsets * offsets
    # x² + y² + z² in the order numpy's sum over three elements adds them, minus its set-up;
    # a NaN distance compares False, so a missing joint is never within reach.
    near = ((squares[..., 0] + squares[..., 1] + squares[..., 2]) < distance_m * distance_m).any(
        axis=-1
    )  # (M, N)
    # A hand always touches its own body: only the other bodies count.
    rows = cast(list[list[bool]], near.tolist())
    return [
        any(row[:owner]) or any(row[owner + 1 :]) for row, owner in zip(rows, owners, strict=True)
    ]
