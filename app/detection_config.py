"""The detection section of the config: when a pose counts as pointing.

Part of the one config model (:class:`app.config.PointbotConfig` holds it as ``detection``);
kept in a module of its own because it is the largest section, the paper's criterion and
pointbot's checks for real people side by side.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from app.config_section import Section as _Section

RayMethod = Literal["shoulder-hand", "head-hand", "elbow-hand"]
Criterion = Literal["height", "elevation"]


class DetectionConfig(_Section):
    """When a pose counts as pointing (paper section 3.1, plus pointbot's robustness checks)."""

    tolerance_m: float = Field(
        default=0.13,
        gt=0.0,
        le=0.5,
        description="Hand within this vertical distance (m) of the same "
        "side's shoulder counts as lifted to shoulder height (paper: 13 cm).",
    )
    hold_s: float = Field(
        default=1.0,
        ge=0.0,
        le=10.0,
        description="The lifted pose must be held this long (s) before the "
        "gesture is recognised (paper: 1 s).",
    )
    release_hysteresis_m: float = Field(
        default=0.05,
        ge=0.0,
        le=0.5,
        description="A live gesture ends only when the hand leaves the band "
        "widened by this much (m), so jitter at the band's edge does not end and restart it.",
    )
    criterion: Criterion = Field(
        default="elevation",
        description="What 'the arm is raised to point' means: 'height' is the paper's hand within "
        "tolerance_m of the shoulder's height; 'elevation' is the levelled shoulder→hand angle "
        "within min_elevation_deg..max_elevation_deg (real people point 7–38° up).",
    )
    min_elevation_deg: float = Field(
        default=-15.0,
        ge=-90.0,
        le=90.0,
        description="Elevation criterion: lowest arm angle (deg above the horizontal) that counts "
        "as pointing, unless floor_pointing is on.",
    )
    max_elevation_deg: float = Field(
        default=50.0,
        ge=-90.0,
        le=90.0,
        description="Elevation criterion: highest arm angle (deg above the horizontal).",
    )
    floor_pointing: bool = Field(
        default=False,
        description="Elevation criterion: also accept arms pointing down at a spot on the floor, "
        "down to floor_elevation_deg (people directing a robot point 30–40° down).",
    )
    floor_elevation_deg: float = Field(
        default=-50.0,
        ge=-90.0,
        le=0.0,
        description="Elevation criterion with floor_pointing: the lowest arm angle (deg).",
    )
    release_hysteresis_deg: float = Field(
        default=8.0,
        ge=0.0,
        le=45.0,
        description="Elevation criterion: a live gesture ends only when the arm leaves the band "
        "widened by this much (deg).",
    )
    require_rise: bool = Field(
        default=True,
        description="Robust: the arm must have swung up into the pose, straight, from at least "
        "rise_deg lower (a pointing arm rises from below; a push extends forward along the arm, "
        "a throw comes down from above, a reach unfolds a bent arm).",
    )
    rise_deg: float = Field(
        default=25.0,
        ge=0.0,
        le=120.0,
        description="Robust: how far (deg) below the held elevation the arm must have been.",
    )
    rise_window_s: float = Field(
        default=1.5,
        ge=0.1,
        le=5.0,
        description="Robust: how long (s) before the hold started to look for the rise.",
    )
    rise_min_extension: float = Field(
        default=0.85,
        ge=0.0,
        le=1.0,
        description="Robust: during the rise the arm's extension (shoulder→hand over its bones) "
        "must stay at least this (it swings up straight rather than unfolding).",
    )
    ray_method: RayMethod = Field(
        default="shoulder-hand",
        description="Which line gives the direction: the paper's shoulder→hand, "
        "or head→hand / elbow→hand for comparison.",
    )
    require_extension: bool = Field(
        default=True,
        description="Robust: the pointing arm must be stretched out, not bent in front of "
        "the body (rejects clapping, reading, carrying).",
    )
    min_extension: float = Field(
        default=0.9,
        ge=0.0,
        le=1.0,
        description="Robust: shoulder→hand distance over the arm's length "
        "(upper arm + forearm + hand); 1 is a perfectly straight arm.",
    )
    min_reach_m: float = Field(
        default=0.30,
        ge=0.0,
        le=1.5,
        description="Robust: the hand must be at least this far (m) from "
        "the shoulder in the top view.",
    )
    max_spread_deg: float = Field(
        default=10.0,
        gt=0.0,
        le=180.0,
        description="Robust: the top-view direction may wander at most "
        "this much (deg) from its running mean during the hold (rejects waving, boxing).",
    )
    check_spread: bool = Field(default=True, description="Robust: apply max_spread_deg.")
    reject_symmetric: bool = Field(
        default=True,
        description="Robust: both arms stretched out in parallel is pushing or pulling, "
        "not pointing.",
    )
    symmetric_angle_deg: float = Field(
        default=30.0,
        gt=0.0,
        le=90.0,
        description="Robust: arms whose top-view directions differ by "
        "less than this (deg) count as parallel.",
    )
    reject_contact: bool = Field(
        default=True,
        description="Robust: a hand touching another person (a handshake, passing "
        "something over) is not pointing.",
    )
    contact_distance_m: float = Field(
        default=0.2,
        ge=0.0,
        le=1.0,
        description="Robust: a hand this close (m) to any joint of another "
        "body counts as touching it.",
    )
    require_tracked_arm: bool = Field(
        default=True,
        description="Robust: the pointing arm's joints must be tracked, not merely inferred, "
        "in at least min_tracked_share of the hold's frames.",
    )
    min_tracked_share: float = Field(
        default=0.3,
        ge=0.0,
        le=1.0,
        description="Robust: share (0..1) of the hold's frames in which the arm is tracked; "
        "brief inferred episodes neither break nor delay the hold.",
    )
    veto_grace_s: float = Field(
        default=0.2,
        ge=0.0,
        le=5.0,
        description="Robust: a veto (both arms out in parallel, a touch) shorter than this (s) "
        "only delays the start; a longer one restarts the hold.",
    )
    tracking_grace_s: float = Field(
        default=0.2,
        ge=0.0,
        le=5.0,
        description="A live gesture survives the arm's joints being "
        "untracked for this long (s) before it ends with reason 'tracking_lost'.",
    )
    settle_speed_mps: float = Field(
        default=0.25,
        ge=0.0,
        le=10.0,
        description="A live gesture emits no updates while the pointing hand moves up or down "
        "faster than this (m/s): the arm is being lowered, so its direction is not meant.",
    )
    update_heading_deg: float = Field(
        default=2.0,
        ge=0.0,
        le=90.0,
        description="A live gesture emits pointing_updated when its "
        "heading moved this much (deg) since the last event.",
    )
    update_speed: float = Field(
        default=0.1, ge=0.0, le=10.0, description="... or when its speed moved this much (px/s)."
    )

    @model_validator(mode="after")
    def _band_ordered(self) -> DetectionConfig:
        if self.min_elevation_deg >= self.max_elevation_deg:
            raise ValueError("min_elevation_deg must be below max_elevation_deg")
        return self

    @property
    def lowest_elevation_deg(self) -> float:
        """The elevation band's lower edge, floor pointing included when it is on."""
        if self.floor_pointing:
            return min(self.min_elevation_deg, self.floor_elevation_deg)
        return self.min_elevation_deg
