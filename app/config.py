"""The one configuration model: every tunable threshold of pointbot lives here.

The GUI sliders, the REST ``/api/config`` endpoint, ``--config FILE`` and the CLI flags all read
and write this model, so a value means the same thing everywhere and is validated once. Presets
are nothing but named sets of these values (see :data:`PRESETS`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Literal

from pydantic import Field, model_validator

from app.config_section import Section as _Section
from app.network_config import HubConfig, NetworkConfig
from app.robot_config import RobotConfig

RayMethod = Literal["shoulder-hand", "head-hand", "elbow-hand"]
Criterion = Literal["height", "elevation"]
LevelMode = Literal["auto", "config", "off"]
PresetName = Literal["robust", "paper"]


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


class SpeedConfig(_Section):
    """Equation 2: the other hand's height relative to the head sets the speed."""

    v_min: float = Field(
        default=1.0, ge=0.0, le=100.0, description="Speed (px/s) at the range's bottom."
    )
    v_max: float = Field(
        default=4.0, ge=0.0, le=100.0, description="Speed (px/s) at the range's top."
    )
    h_min_m: float = Field(
        default=-0.6, ge=-2.0, le=2.0, description="Hand-minus-head height (m) that maps to v_min."
    )
    h_max_m: float = Field(
        default=0.6, ge=-2.0, le=2.0, description="Hand-minus-head height (m) that maps to v_max."
    )

    @model_validator(mode="after")
    def _ordered(self) -> SpeedConfig:
        if self.h_min_m >= self.h_max_m:
            raise ValueError("h_min_m must be below h_max_m")
        if self.v_min > self.v_max:
            raise ValueError("v_min must not exceed v_max")
        return self


class FilterConfig(_Section):
    """One Euro filter (Casiez et al. 2012) on every joint, against sensor jitter."""

    enabled: bool = Field(default=True, description="Filter joints before recognition.")
    min_cutoff_hz: float = Field(
        default=1.5,
        gt=0.0,
        le=30.0,
        description="Cutoff (Hz) when a joint is still: lower is smoother but lags more.",
    )
    beta: float = Field(
        default=10.0,
        ge=0.0,
        le=100.0,
        description="How fast the cutoff rises with joint speed (1/m): "
        "higher lags less during fast moves.",
    )
    d_cutoff_hz: float = Field(
        default=1.0, gt=0.0, le=30.0, description="Cutoff (Hz) of the speed estimate."
    )


class BodyConfig(_Section):
    """Which skeletons are plausible people rather than sensor noise."""

    check_plausibility: bool = Field(default=True, description="Reject implausible skeletons.")
    min_tracked_joints: int = Field(
        default=12, ge=0, le=25, description="Fewer tracked (not inferred) joints than this: noise."
    )
    min_torso_m: float = Field(
        default=0.35,
        ge=0.0,
        le=2.0,
        description="Head-to-SpineBase distance (m) below this: noise.",
    )
    max_torso_m: float = Field(
        default=1.0, ge=0.0, le=3.0, description="Head-to-SpineBase distance (m) above this: noise."
    )
    min_arm_bone_m: float = Field(
        default=0.12,
        ge=0.0,
        le=1.0,
        description="Upper arm or forearm shorter than this (m): noise.",
    )
    max_arm_bone_m: float = Field(
        default=0.50,
        ge=0.0,
        le=2.0,
        description="Upper arm or forearm longer than this (m): noise.",
    )


class OperatorConfig(_Section):
    """Who steers when several people are in view."""

    lost_timeout_s: float = Field(
        default=2.0,
        ge=0.0,
        le=60.0,
        description="The operator keeps control until unseen this long (s).",
    )


class SensorConfig(_Section):
    """Which sensor this is, where it stands in the map frame and how it is tilted (6-DoF).

    The map frame is ROS's REP-103 ``map``: metres, x east, y north, z up from the floor. The
    defaults are the paper's pose: facing south, 0.9 m above the floor at the map's origin.
    """

    id: str = Field(
        default="sensor",
        min_length=1,
        max_length=64,
        pattern=r"^[A-Za-z0-9_\-]+$",
        description="The sensor's name in events and on the network (letters, digits, _ and -).",
    )
    position_m: list[float] = Field(
        default_factory=lambda: [0.0, 0.0, 0.9],
        min_length=3,
        max_length=3,
        description="The sensor's position in the map frame (m): x east, y north, z height "
        "above the floor.",
    )
    yaw_deg: float = Field(
        default=0.0,
        ge=-360.0,
        le=360.0,
        description="The sensor's rotation on the map (deg, clockwise) "
        "from the paper's pose, facing south with the person facing it.",
    )
    pitch_deg: float = Field(
        default=0.0,
        ge=-60.0,
        le=60.0,
        description="The sensor's pitch (deg); positive: pitched down, nose toward the floor. "
        "Used with level='config', and by 'auto' until it has an estimate.",
    )
    roll_deg: float = Field(
        default=0.0,
        ge=-60.0,
        le=60.0,
        description="The sensor's roll (deg); positive: clockwise as seen from behind it.",
    )
    level: LevelMode = Field(
        default="auto",
        description="How skeletons are levelled before heights and elevations are judged: "
        "'auto' estimates the tilt from standing people's spines (pitch_deg/roll_deg until "
        "0.3 s of evidence), 'config' uses pitch_deg/roll_deg, 'off' judges camera space as is.",
    )

    @model_validator(mode="after")
    def _finite_position(self) -> SensorConfig:
        if not all(math.isfinite(v) and abs(v) <= 10000.0 for v in self.position_m):
            raise ValueError("position_m must be three finite coordinates within 10 km")
        return self


class PointbotConfig(_Section):
    """Every tunable of pointbot, grouped by the part of the system it tunes."""

    preset: PresetName | Literal["custom"] = Field(
        default="robust", description="Which preset the detection and filter values came from."
    )
    detection: DetectionConfig = Field(default_factory=DetectionConfig)
    speed: SpeedConfig = Field(default_factory=SpeedConfig)
    filter: FilterConfig = Field(default_factory=FilterConfig)
    body: BodyConfig = Field(default_factory=BodyConfig)
    operator: OperatorConfig = Field(default_factory=OperatorConfig)
    sensor: SensorConfig = Field(default_factory=SensorConfig)
    robot: RobotConfig = Field(default_factory=RobotConfig)
    network: NetworkConfig = Field(default_factory=NetworkConfig)
    hub: HubConfig = Field(default_factory=HubConfig)
    publish: list[str] = Field(
        default_factory=list,
        description="Where to publish frames, events and state: zenoh://HOST:PORT endpoints "
        "(the same as serve --publish).",
    )

    @model_validator(mode="after")
    def _publish_urls(self) -> PointbotConfig:
        for url in self.publish:
            if not url.startswith("zenoh://"):
                raise ValueError(f"publish: {url!r} is not a zenoh://HOST:PORT endpoint")
        return self

    def with_preset(self, name: PresetName) -> PointbotConfig:
        """A copy with the preset's values applied over this config's other settings."""
        return self.patched({**PRESETS[name], "preset": name})

    def patched(self, patch: dict[str, Any]) -> PointbotConfig:
        """A validated copy with a (nested, partial) patch applied; raises ValidationError."""
        return PointbotConfig.model_validate(_deep_merge(self.model_dump(), patch))

    @classmethod
    def load(cls, path: str | Path) -> PointbotConfig:
        """Reads a JSON config file: a partial config over the defaults (a preset key first)."""
        data = json.loads(Path(path).read_text(encoding="utf-8"))
        if not isinstance(data, dict):
            raise ValueError(f"{path}: a config file must hold a JSON object")
        base = cls()
        if "preset" in data and data["preset"] in PRESETS:
            base = base.with_preset(data["preset"])
        return base.patched(data)


def _deep_merge(base: dict[str, Any], patch: dict[str, Any]) -> dict[str, Any]:
    merged = dict(base)
    for key, value in patch.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = _deep_merge(merged[key], value)
        else:
            merged[key] = value
    return merged


#: Presets as plain config values. ``paper`` is the paper's criterion alone, unfiltered.
PRESETS: dict[str, dict[str, Any]] = {
    "robust": {
        "detection": {
            "require_extension": True,
            "check_spread": True,
            "reject_symmetric": True,
            "reject_contact": True,
            "require_tracked_arm": True,
            "criterion": "elevation",
            "require_rise": True,
        },
        "filter": {"enabled": True},
        "body": {"check_plausibility": True},
        "sensor": {"level": "auto"},
    },
    "paper": {
        "detection": {
            "require_extension": False,
            "check_spread": False,
            "reject_symmetric": False,
            "reject_contact": False,
            "require_tracked_arm": False,
            "criterion": "height",
            "require_rise": False,
        },
        "filter": {"enabled": False},
        "body": {"check_plausibility": False},
        "sensor": {"level": "off"},
    },
}


def preset_config(name: PresetName) -> PointbotConfig:
    """The default config with a preset applied."""
    return PointbotConfig().with_preset(name)
