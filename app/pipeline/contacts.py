"""Does a hand touch another person? One array operation per step, for every candidate hand.

A handshake or handing something over looks like pointing (a hand out at shoulder height), so the
recognizer rejects a hand that lies within a contact distance of another plausible body. With
several people in view this is the check that grows with the crowd: every candidate hand against
every joint of every other body.
"""

from __future__ import annotations

from collections.abc import Sequence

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
    stacked = np.asarray(joints)  # (N, J, 3)
    bodies, per_body = stacked.shape[0], stacked.shape[1]
    # Coordinate-major, so that every step below runs along rows of all N*J joints: numpy is
    # several times slower broadcasting over a trailing axis of three.
    coords = stacked.reshape(-1, 3).T.copy()  # (3, N*J)
    points = coords.take([o * per_body + h for o, h in zip(owners, hands, strict=True)], axis=1)
    squares = coords[:, None, :] - points[:, :, None]  # (3, M, N*J) offsets, squared in place
    squares *= squares
    # x² + y² + z², added in this order; a NaN distance compares False, so a missing joint is
    # never within reach.
    near = (squares[0] + squares[1] + squares[2]) < distance_m * distance_m  # (M, N*J)
    # Few joints are within reach of a hand (its own wrist, thumb and fingertip, and whatever it
    # touches), so the near ones are walked one by one rather than reduced per body. The array
    # methods rather than np.flatnonzero: its Python wrapper costs as much as the search.
    touching = [False] * len(owners)
    row_length = bodies * per_body
    for index in near.ravel().nonzero()[0].tolist():
        hand, joint = divmod(index, row_length)
        if joint // per_body != owners[hand]:  # only the other bodies count
            touching[hand] = True
    return touching
