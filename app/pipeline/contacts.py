"""Does a hand touch another person? One array operation per step, for every candidate hand.

A handshake or handing something over looks like pointing (a hand out at shoulder height), so the
recognizer rejects a hand that lies within a contact distance of another plausible body. With
several people in view this is the check that grows with the crowd: every candidate hand against
every joint of every other body.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

#: Where absent (NaN) joints are put so that they never come within reach of a hand.
_FAR_M = 1e6


def hands_touching(
    joints: Sequence[np.ndarray] | np.ndarray,
    owners: Sequence[int],
    hands: Sequence[int],
    distance_m: float,
) -> list[bool]:
    """For each candidate hand (body ``owners[k]``, joint ``hands[k]``): is it within
    ``distance_m`` of any joint of any *other* body in ``joints`` (``(25, 3)`` arrays, or all
    of them as one ``(N, 25, 3)`` array)?"""
    stacked = np.asarray(joints)  # (N, 25, 3)
    stacked = np.where(np.isnan(stacked), _FAR_M, stacked)
    points = stacked[owners, hands]  # (M, 3)
    offsets = stacked[None] - points[:, None, None]  # (M, N, 25, 3)
    squares = offsets * offsets
    # x² + y² + z² in the order numpy's sum over three elements adds them, minus its set-up.
    nearest = (squares[..., 0] + squares[..., 1] + squares[..., 2]).min(axis=-1)  # (M, N)
    nearest[np.arange(len(owners)), owners] = np.inf  # a hand always touches its own body
    return (nearest < distance_m * distance_m).any(axis=-1).tolist()
