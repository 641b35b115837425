"""Reader of NTU RGB+D ``.skeleton`` files: real Kinect v2 recordings, 30 frames per second.

The format is plain text (CRLF line ends in the distributed files): the frame count, then per
frame the body count and per body an info line (tracking id, clipped edges, hand states, lean,
tracking state), the joint count (25) and one line per joint of ``x y z depthX depthY colorX
colorY orientationW orientationX orientationY orientationZ trackingState``. Positions are
already Kinect v2 camera-space metres, so only the 3D position and the tracking state are kept.
The files have no timestamps: frame ``i`` is at ``i / 30`` s.

Errors are :class:`~.frame_format.FrameFormatError` naming the file, the line and the problem.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from app.device.frame_format import FrameFormatError
from app.pipeline.skeleton import NUM_JOINTS, Body, Frame

NTU_FPS = 30.0
#: More bodies than this in one frame is not something the Kinect v2 reports (it tracks six).
MAX_NTU_BODIES = 6


class _Lines:
    """Numbered, stripped lines of a file, with located errors."""

    def __init__(self, path: Path) -> None:
        self.path = path
        with path.open("r", encoding="utf-8", errors="strict", newline="") as handle:
            try:
                self.lines = handle.read().splitlines()
            except UnicodeDecodeError as error:
                raise FrameFormatError(str(path), f"not a text file ({error})") from None
        self.index = 0

    def where(self, line_no: int | None = None) -> str:
        return f"{self.path}: line {line_no if line_no is not None else self.index}"

    def next(self, what: str) -> tuple[int, list[str]]:
        while self.index < len(self.lines):
            self.index += 1
            text = self.lines[self.index - 1].strip()
            if text:
                return self.index, text.split()
        raise FrameFormatError(
            f"{self.path}: line {self.index + 1}",
            f"file ends where {what} was expected (truncated?)",
        )

    def integer(self, what: str, low: int, high: int) -> int:
        line_no, fields = self.next(what)
        if len(fields) != 1:
            raise FrameFormatError(
                self.where(line_no), f"expected {what}, got {' '.join(fields)!r}"
            )
        try:
            value = int(fields[0])
        except ValueError:
            raise FrameFormatError(
                self.where(line_no), f"expected {what} (an integer), got {fields[0]!r}"
            ) from None
        if not low <= value <= high:
            raise FrameFormatError(self.where(line_no), f"{what} {value} is not in {low}..{high}")
        return value


def read_ntu(path: str | Path, fps: float = NTU_FPS) -> Iterator[Frame]:
    """Reads an NTU RGB+D skeleton file lazily as frames at ``fps`` (30 Hz by default)."""
    lines = _Lines(Path(path))
    frame_count = lines.integer("the frame count", 0, 10_000_000)
    for frame_index in range(frame_count):
        body_count = lines.integer(f"the body count of frame {frame_index + 1}", 0, MAX_NTU_BODIES)
        bodies = []
        for _ in range(body_count):
            line_no, info = lines.next("a body info line")
            if len(info) != 10:
                raise FrameFormatError(
                    lines.where(line_no), f"a body info line has 10 values, got {len(info)}"
                )
            body_id = info[0]
            joint_count = lines.integer("the joint count", 0, 1000)
            if joint_count != NUM_JOINTS:
                raise FrameFormatError(
                    lines.where(), f"expected {NUM_JOINTS} joints (Kinect v2), got {joint_count}"
                )
            joints = np.empty((NUM_JOINTS, 3))
            tracking = np.empty(NUM_JOINTS, np.int8)
            for j in range(NUM_JOINTS):
                line_no, fields = lines.next(f"joint {j + 1} of body {body_id}")
                if len(fields) != 12:
                    raise FrameFormatError(
                        lines.where(line_no), f"a joint line has 12 values, got {len(fields)}"
                    )
                try:
                    x, y, z = (float(v) for v in fields[:3])
                    state = int(fields[11])
                except ValueError:
                    raise FrameFormatError(
                        lines.where(line_no), f"a joint line has a non-number: {' '.join(fields)!r}"
                    ) from None
                if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
                    raise FrameFormatError(lines.where(line_no), "non-finite joint coordinate")
                if state not in (0, 1, 2):
                    raise FrameFormatError(
                        lines.where(line_no), f"tracking state must be 0, 1 or 2, got {state}"
                    )
                joints[j] = (x, y, z)
                tracking[j] = state
            # An untracked joint's coordinates are meaningless (often zeros): make it absent.
            joints[tracking == 0] = np.nan
            bodies.append(Body.from_arrays(body_id, joints, tracking))
        yield Frame(frame_index / fps, tuple(bodies))
    while lines.index < len(lines.lines):
        lines.index += 1
        if lines.lines[lines.index - 1].strip():
            raise FrameFormatError(
                lines.where(), f"unexpected data after the {frame_count} frames the file declares"
            )
