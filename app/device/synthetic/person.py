"""A synthetic person: a body shape at a place, posed by motions, rendered to skeleton frames.

Rendering is pure (time in, joints out), so frames can be generated for any time grid and ground
truth can be computed from the same motion that produced them.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from app.device.synthetic.body_model import (
    BODY_PRESETS,
    BodyShape,
    Placement,
    Pose,
    forward_kinematics,
)
from app.device.synthetic.motions import Motion, Sway
from app.pipeline.skeleton import Body, Frame


@dataclass(frozen=True, slots=True)
class SyntheticPerson:
    """Who is rendered: an id, a body size, a place and a personal sway."""

    body_id: str = "operator"
    shape: BodyShape = BODY_PRESETS["medium"]
    placement: Placement = field(default_factory=Placement)
    sway: Sway | None = field(default_factory=Sway)

    def placement_for(self, motion: Motion | None, t_motion: float) -> Placement:
        """Where the body is during a motion: motions such as walking move it."""
        placement_at = getattr(motion, "placement_at", None)
        return placement_at(t_motion, self.placement) if placement_at else self.placement

    def at(self, placement: Placement) -> SyntheticPerson:
        """The same person standing elsewhere."""
        return replace(self, placement=placement)

    def joints(self, motion: Motion | None, t_motion: float, t_abs: float) -> np.ndarray:
        """The ``(25, 3)`` joints at ``t_motion`` into ``motion`` (None: idle) at time ``t_abs``."""
        placement = self.placement_for(motion, t_motion)
        pose = motion.pose(t_motion, self.shape, placement) if motion is not None else Pose()
        shift = np.asarray(pose.torso_shift, dtype=np.float64)
        if self.sway is not None:
            shift = shift + self.sway.shift(t_abs)
        return forward_kinematics(
            self.shape,
            placement,
            Pose(left_hand=pose.left_hand, right_hand=pose.right_hand, torso_shift=shift),
        )

    def body(self, motion: Motion | None, t_motion: float, t_abs: float) -> Body:
        return Body.from_arrays(self.body_id, self.joints(motion, t_motion, t_abs))


@dataclass(frozen=True, slots=True)
class Segment:
    """A motion starting at an absolute time."""

    t_start: float
    motion: Motion
    #: Where the person stands for this motion (None: the person's own placement).
    placement: Placement | None = None

    @property
    def t_end(self) -> float:
        return self.t_start + self.motion.duration_s

    def person(self, base: SyntheticPerson) -> SyntheticPerson:
        return base if self.placement is None else base.at(self.placement)

    def end_placement(self, base: SyntheticPerson) -> Placement:
        """Where the motion leaves the person (walks move them)."""
        person = self.person(base)
        return person.placement_for(self.motion, self.motion.duration_s)


@dataclass(frozen=True, slots=True)
class Actor:
    """A person with a script: motions at times, idle in between, present only in some windows.

    ``present`` lists ``(t_from, t_to)`` windows in which the person exists; ``None`` means
    always. Outside every segment the person stands idle where the last segment left them.
    With ``field_of_view`` the person is only seen inside the sensor's view (:func:`in_view`).
    """

    person: SyntheticPerson
    segments: Sequence[Segment] = ()
    present: Sequence[tuple[float, float]] | None = None
    field_of_view: bool = False

    def visible(self, t: float) -> bool:
        return self.present is None or any(a <= t < b for a, b in self.present)

    def body_at(self, t: float) -> Body | None:
        if not self.visible(t):
            return None
        body = self._body(t)
        if self.field_of_view and not in_view(body.joints):
            return None
        return body

    def _body(self, t: float) -> Body:
        last: Segment | None = None
        for segment in self.segments:
            if segment.t_start <= t < segment.t_end:
                return segment.person(self.person).body(segment.motion, t - segment.t_start, t)
            if segment.t_end <= t and (last is None or segment.t_end >= last.t_end):
                last = segment
        person = self.person if last is None else self.person.at(last.end_placement(self.person))
        return person.body(None, 0.0, t)


#: Kinect v2 depth range and half the horizontal field of view (70.6° in all).
KINECT_V2_RANGE_M = (0.5, 4.5)
KINECT_V2_HALF_FOV_DEG = 35.3


def in_view(joints: np.ndarray) -> bool:
    """Whether a Kinect v2 would track this body: its SpineBase inside range and view cone."""
    x, _, z = joints[0]
    if not KINECT_V2_RANGE_M[0] <= z <= KINECT_V2_RANGE_M[1]:
        return False
    return abs(math.degrees(math.atan2(x, z))) <= KINECT_V2_HALF_FOV_DEG


def frame_times(t0: float, duration_s: float, fps: float) -> np.ndarray:
    """The frame grid ``t0 + k / fps`` covering ``[t0, t0 + duration_s)``."""
    count = int(np.ceil(duration_s * fps - 1e-9))
    return t0 + np.arange(max(count, 0)) / fps


def render_actors(actors: Sequence[Actor], times: Sequence[float]) -> Iterator[Frame]:
    """Clean frames (no sensor model) of every visible actor at each time."""
    for t in times:
        bodies = tuple(b for b in (a.body_at(float(t)) for a in actors) if b is not None)
        yield Frame(float(t), bodies)
