"""Natural variation between people and between trials of the accuracy protocol.

A person asked to point "north-west" does not hold a perfect arm at exactly 315°: the arm is
off by a few degrees, a little above or below the horizontal, the body is not square to the
sensor, and people differ in size. :class:`PoseVariation` says how large each effect is and
:func:`sample_trial` draws one trial's worth of it from a seeded generator, so a trial set is
reproducible from ``(seed, trials)`` alone.

Where the default magnitudes come from (see docs/evaluation.md for the discussion):

- **aim error**, σ = 2.0° on the map heading, Gaussian, independent per trial. Observers locate
  the target of a stretched-arm pointing gesture to within about 3° (Bangerter & Oppenheimer
  2006, *Gesture* 6(1)); that figure contains the pointer's motor scatter *and* the observer's
  reading error, so the pointer's own scatter is below it. The paper's mean absolute error
  of 3.59° is a Gaussian σ of about 4.5° for person and Kinect v1 together; 2° for the person
  alone sits below both bounds.
- **elevation**: taken from real people, not from the paper's instruction. Levelled to the
  world's vertical, the arms of ten real NTU RGB+D "pointing to something" recordings rise
  +7° to +38° above the horizontal (median about +17°): σ = 8° about +17°, clipped to 3–40°.
  :meth:`PoseVariation.floor` points at a spot on the floor instead (30–40° down, as people
  directing a robot do), and :meth:`PoseVariation.paper_pose` is the paper's "hand at shoulder
  level" (σ = 4° about the horizontal, within ±9°).
- **torso turn**: people turn the trunk part of the way towards a lateral target; modelled as
  15 % of the target's angle off straight ahead plus σ = 4° of random facing. The arm still
  points where it points (the hand is placed relative to its shoulder), but the head and the
  elbow move with the body, which matters for the head→hand and elbow→hand rays.
- **standing spot**: the person stands on a mark 1 m from the sensor within σ = 3 cm.
- **body size**: stature σ = 8 cm about 1.71 m (a mixed adult population; within one sex the
  sd is about 7 cm), clipped to 1.50–1.95 m, with shoulder width and arm length varying by
  σ = 5 % and 3 % independently of stature (people of one height differ in build).
- **handedness**: for straight-ahead targets 90 % use the right arm; otherwise the arm on the
  target's side (``natural_arm``).
- **timing**: raise 0.7–1.1 s, hold 1.6–2.2 s (always longer than the recognizer's 1 s), the
  speed hand at 0–0.3 m above the head (outside the shoulder band, as the paper's pose has it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from app.device.synthetic import BodyShape, Placement
from app.device.synthetic.body_model import Side
from app.device.synthetic.operator import natural_arm, wrap_deg


@dataclass(frozen=True, slots=True)
class PoseVariation:
    """Magnitudes of the natural variation; ``PoseVariation.none()`` is the ideal person."""

    aim_sd_deg: float = 2.0
    elevation_mean_deg: float = 17.0
    elevation_sd_deg: float = 8.0
    elevation_min_deg: float = 3.0
    elevation_max_deg: float = 40.0
    torso_turn_fraction: float = 0.15
    facing_sd_deg: float = 4.0
    position_sd_m: float = 0.03
    height_mean_m: float = 1.71
    height_sd_m: float = 0.08
    height_range_m: tuple[float, float] = (1.50, 1.95)
    shoulder_width_sd: float = 0.05
    arm_length_sd: float = 0.03
    right_handed_fraction: float = 0.9

    @classmethod
    def paper_pose(cls) -> PoseVariation:
        """The paper's instruction, "hand at shoulder level": 4° about the horizontal, ±9°."""
        return cls(
            elevation_mean_deg=0.0,
            elevation_sd_deg=4.0,
            elevation_min_deg=-9.0,
            elevation_max_deg=9.0,
        )

    @classmethod
    def floor(cls) -> PoseVariation:
        """Pointing down at a spot on the floor, 30–40° below the horizontal."""
        return cls(
            elevation_mean_deg=-35.0,
            elevation_sd_deg=3.0,
            elevation_min_deg=-40.0,
            elevation_max_deg=-30.0,
        )

    @classmethod
    def none(cls) -> PoseVariation:
        """Every trial the same medium adult, square to the sensor, pointing perfectly level."""
        return cls(
            aim_sd_deg=0.0,
            elevation_mean_deg=0.0,
            elevation_sd_deg=0.0,
            torso_turn_fraction=0.0,
            facing_sd_deg=0.0,
            position_sd_m=0.0,
            height_mean_m=1.75,
            height_sd_m=0.0,
            shoulder_width_sd=0.0,
            arm_length_sd=0.0,
            right_handed_fraction=1.0,
        )


@dataclass(frozen=True, slots=True)
class TrialSpec:
    """Everything that makes one trial differ from another (the sensor noise's seed included)."""

    direction: str
    heading_deg: float
    index: int
    seed: int
    shape: BodyShape
    placement: Placement
    arm: Side
    aim_error_deg: float
    elevation_deg: float
    raise_s: float
    hold_s: float
    speed_hand_height_m: float
    idle_s: float


def sample_shape(rng: np.random.Generator, variation: PoseVariation) -> BodyShape:
    """A body: stature from the population, build varying independently of it."""
    lo, hi = variation.height_range_m
    height = float(np.clip(rng.normal(variation.height_mean_m, variation.height_sd_m), lo, hi))
    base = BodyShape.from_height(height, name=f"h{height:.2f}")
    width = max(0.5, 1.0 + rng.normal(0.0, variation.shoulder_width_sd))
    arm = max(0.5, 1.0 + rng.normal(0.0, variation.arm_length_sd))
    return BodyShape.from_height(
        height,
        name=base.name,
        shoulder_width_m=base.shoulder_width_m * width,
        upper_arm_m=base.upper_arm_m * arm,
        forearm_m=base.forearm_m * arm,
        hand_m=base.hand_m * arm,
    )


def sample_trial(
    rng: np.random.Generator,
    direction: str,
    heading_deg: float,
    index: int,
    variation: PoseVariation,
    distance_m: float = 1.0,
) -> TrialSpec:
    """One trial at ``heading_deg``; draws in a fixed order so a seed means one trial set."""
    shape = sample_shape(rng, variation)
    off_axis = wrap_deg(heading_deg)
    facing = variation.torso_turn_fraction * off_axis + rng.normal(0.0, variation.facing_sd_deg)
    placement = Placement(
        x_m=float(rng.normal(0.0, variation.position_sd_m)),
        z_m=float(distance_m + rng.normal(0.0, variation.position_sd_m)),
        facing_deg=float(facing),
    )
    aim = float(rng.normal(0.0, variation.aim_sd_deg))
    elevation = float(
        np.clip(
            rng.normal(variation.elevation_mean_deg, variation.elevation_sd_deg),
            variation.elevation_min_deg,
            variation.elevation_max_deg,
        )
    )
    right_handed = rng.random() < variation.right_handed_fraction
    arm: Side
    if math.isclose(off_axis, 0.0, abs_tol=1e-9):
        arm = "right" if right_handed else "left"
    else:
        arm = natural_arm(heading_deg + aim, placement.facing_deg)
    raise_s = float(rng.uniform(0.7, 1.1))
    hold_s = float(rng.uniform(1.6, 2.2))
    speed_hand = float(rng.uniform(0.0, 0.3))
    seed = int(rng.integers(0, 2**31 - 1))
    return TrialSpec(
        direction=direction,
        heading_deg=heading_deg,
        index=index,
        seed=seed,
        shape=shape,
        placement=placement,
        arm=arm,
        aim_error_deg=aim,
        elevation_deg=elevation,
        raise_s=raise_s,
        hold_s=hold_s,
        speed_hand_height_m=speed_hand,
        idle_s=1.0,
    )
