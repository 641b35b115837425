"""The one configuration model: every tunable threshold of pointbot lives here.

The GUI sliders, the REST ``/api/config`` endpoint, ``--config FILE`` and the CLI flags all read
and write this model, so a value means the same thing everywhere and is validated once. Presets
are nothing but named sets of these values (see :data:`PRESETS`).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Literal

from pydantic import Field, model_validator

from app.config_section import Section as _Section
from app.robot_config import RobotConfig

RayMethod = Literal["shoulder-hand", "head-hand", "elbow-hand"]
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


class SourceConfig(_Section):
    """How the live pipeline treats its frame source (the dead-man rule)."""

    stall_timeout_s: float = Field(
        default=1.0,
        gt=0.0,
        le=10.0,
        description="With no frame for this long (wall clock), the operator's gesture ends "
        "(reason source_stalled), tracking is lost and the robot stops (s).",
    )
    max_tracks: int = Field(
        default=64,
        ge=1,
        le=1024,
        description="The most bodies tracked at once; the longest unseen are dropped first.",
    )


class SensorConfig(_Section):
    """Where the sensor stands on the map."""

    yaw_deg: float = Field(
        default=0.0,
        ge=-360.0,
        le=360.0,
        description="The sensor's rotation on the map (deg, clockwise) "
        "from the paper's pose, facing south with the person facing it.",
    )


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
    source: SourceConfig = Field(default_factory=SourceConfig)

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
        },
        "filter": {"enabled": True},
        "body": {"check_plausibility": True},
    },
    "paper": {
        "detection": {
            "require_extension": False,
            "check_spread": False,
            "reject_symmetric": False,
            "reject_contact": False,
            "require_tracked_arm": False,
        },
        "filter": {"enabled": False},
        "body": {"check_plausibility": False},
    },
}


def preset_config(name: PresetName) -> PointbotConfig:
    """The default config with a preset applied."""
    return PointbotConfig().with_preset(name)
