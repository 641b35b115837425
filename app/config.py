"""The one configuration model: every tunable threshold of pointbot lives here.

The GUI sliders, the REST ``/api/config`` endpoint, ``--config FILE`` and the CLI flags all read
and write this model, so a value means the same thing everywhere and is validated once. Presets
are nothing but named sets of these values (see :data:`PRESETS`).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

RayMethod = Literal["shoulder-hand", "head-hand", "elbow-hand"]
PresetName = Literal["robust", "paper"]


class _Section(BaseModel):
    # strict: a config is a control surface; "1.5" is not a number and "yes" is not a bool
    # (pydantic's lax mode would accept both). An int still counts as a float.
    model_config = ConfigDict(extra="forbid", validate_assignment=True, strict=True)


class DetectionConfig(_Section):
    """When a pose counts as pointing (paper section 3.1, plus pointbot's robustness checks)."""

    tolerance_m: float = Field(
        0.13,
        gt=0.0,
        le=0.5,
        description="Hand within this vertical distance (m) of the same "
        "side's shoulder counts as lifted to shoulder height (paper: 13 cm).",
    )
    hold_s: float = Field(
        1.0,
        ge=0.0,
        le=10.0,
        description="The lifted pose must be held this long (s) before the "
        "gesture is recognised (paper: 1 s).",
    )
    release_hysteresis_m: float = Field(
        0.05,
        ge=0.0,
        le=0.5,
        description="A live gesture ends only when the hand leaves the band "
        "widened by this much (m), so jitter at the band's edge does not end and restart it.",
    )
    ray_method: RayMethod = Field(
        "shoulder-hand",
        description="Which line gives the direction: the paper's shoulder→hand, "
        "or head→hand / elbow→hand for comparison.",
    )
    require_extension: bool = Field(
        True,
        description="Robust: the pointing arm must be stretched out, not bent in front of "
        "the body (rejects clapping, reading, carrying).",
    )
    min_extension: float = Field(
        0.9,
        ge=0.0,
        le=1.0,
        description="Robust: shoulder→hand distance over the arm's length "
        "(upper arm + forearm + hand); 1 is a perfectly straight arm.",
    )
    min_reach_m: float = Field(
        0.30,
        ge=0.0,
        le=1.5,
        description="Robust: the hand must be at least this far (m) from "
        "the shoulder in the top view.",
    )
    max_spread_deg: float = Field(
        10.0,
        gt=0.0,
        le=180.0,
        description="Robust: the top-view direction may wander at most "
        "this much (deg) from its running mean during the hold (rejects waving, boxing).",
    )
    check_spread: bool = Field(True, description="Robust: apply max_spread_deg.")
    reject_symmetric: bool = Field(
        True,
        description="Robust: both arms stretched out in parallel is pushing or pulling, "
        "not pointing.",
    )
    symmetric_angle_deg: float = Field(
        30.0,
        gt=0.0,
        le=90.0,
        description="Robust: arms whose top-view directions differ by "
        "less than this (deg) count as parallel.",
    )
    reject_contact: bool = Field(
        True,
        description="Robust: a hand touching another person (a handshake, passing "
        "something over) is not pointing.",
    )
    contact_distance_m: float = Field(
        0.2,
        ge=0.0,
        le=1.0,
        description="Robust: a hand this close (m) to any joint of another "
        "body counts as touching it.",
    )
    require_tracked_arm: bool = Field(
        True,
        description="Robust: the pointing arm's joints must be tracked, not merely inferred, "
        "in at least min_tracked_share of the hold's frames.",
    )
    min_tracked_share: float = Field(
        0.3,
        ge=0.0,
        le=1.0,
        description="Robust: share (0..1) of the hold's frames in which the arm is tracked; "
        "brief inferred episodes neither break nor delay the hold.",
    )
    veto_grace_s: float = Field(
        0.2,
        ge=0.0,
        le=5.0,
        description="Robust: a veto (both arms out in parallel, a touch) shorter than this (s) "
        "only delays the start; a longer one restarts the hold.",
    )
    tracking_grace_s: float = Field(
        0.2,
        ge=0.0,
        le=5.0,
        description="A live gesture survives the arm's joints being "
        "untracked for this long (s) before it ends with reason 'tracking_lost'.",
    )
    settle_speed_mps: float = Field(
        0.25,
        ge=0.0,
        le=10.0,
        description="A live gesture emits no updates while the pointing hand moves up or down "
        "faster than this (m/s): the arm is being lowered, so its direction is not meant.",
    )
    update_heading_deg: float = Field(
        2.0,
        ge=0.0,
        le=90.0,
        description="A live gesture emits pointing_updated when its "
        "heading moved this much (deg) since the last event.",
    )
    update_speed: float = Field(
        0.1, ge=0.0, le=10.0, description="... or when its speed moved this much (px/s)."
    )


class SpeedConfig(_Section):
    """Equation 2: the other hand's height relative to the head sets the speed."""

    v_min: float = Field(1.0, ge=0.0, le=100.0, description="Speed (px/s) at the range's bottom.")
    v_max: float = Field(4.0, ge=0.0, le=100.0, description="Speed (px/s) at the range's top.")
    h_min_m: float = Field(
        -0.6, ge=-2.0, le=2.0, description="Hand-minus-head height (m) that maps to v_min."
    )
    h_max_m: float = Field(
        0.6, ge=-2.0, le=2.0, description="Hand-minus-head height (m) that maps to v_max."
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

    enabled: bool = Field(True, description="Filter joints before recognition.")
    min_cutoff_hz: float = Field(
        1.5,
        gt=0.0,
        le=30.0,
        description="Cutoff (Hz) when a joint is still: lower is smoother but lags more.",
    )
    beta: float = Field(
        10.0,
        ge=0.0,
        le=100.0,
        description="How fast the cutoff rises with joint speed (1/m): "
        "higher lags less during fast moves.",
    )
    d_cutoff_hz: float = Field(
        1.0, gt=0.0, le=30.0, description="Cutoff (Hz) of the speed estimate."
    )


class BodyConfig(_Section):
    """Which skeletons are plausible people rather than sensor noise."""

    check_plausibility: bool = Field(True, description="Reject implausible skeletons.")
    min_tracked_joints: int = Field(
        12, ge=0, le=25, description="Fewer tracked (not inferred) joints than this: noise."
    )
    min_torso_m: float = Field(
        0.35, ge=0.0, le=2.0, description="Head-to-SpineBase distance (m) below this: noise."
    )
    max_torso_m: float = Field(
        1.0, ge=0.0, le=3.0, description="Head-to-SpineBase distance (m) above this: noise."
    )
    min_arm_bone_m: float = Field(
        0.12, ge=0.0, le=1.0, description="Upper arm or forearm shorter than this (m): noise."
    )
    max_arm_bone_m: float = Field(
        0.50, ge=0.0, le=2.0, description="Upper arm or forearm longer than this (m): noise."
    )


class OperatorConfig(_Section):
    """Who steers when several people are in view."""

    lost_timeout_s: float = Field(
        2.0, ge=0.0, le=60.0, description="The operator keeps control until unseen this long (s)."
    )


class SourceConfig(_Section):
    """How the live pipeline treats its frame source (the dead-man rule)."""

    stall_timeout_s: float = Field(
        1.0,
        gt=0.0,
        le=10.0,
        description="With no frame for this long (wall clock), the operator's gesture ends "
        "(reason source_stalled), tracking is lost and the robot stops (s).",
    )
    max_tracks: int = Field(
        64,
        ge=1,
        le=1024,
        description="The most bodies tracked at once; the longest unseen are dropped first.",
    )


class SensorConfig(_Section):
    """Where the sensor stands on the map."""

    yaw_deg: float = Field(
        0.0,
        ge=-360.0,
        le=360.0,
        description="The sensor's rotation on the map (deg, clockwise) "
        "from the paper's pose, facing south with the person facing it.",
    )


class RobotConfig(_Section):
    """The simulated robot and how it follows the commands."""

    controller: Literal["open-loop", "feedback"] = Field(
        "feedback",
        description="open-loop holds the last pointed heading (the paper); feedback "
        "follows the pointed corridor with wall sensing.",
    )
    radius: float = Field(
        1.5,
        gt=0.0,
        le=50.0,
        description="Robot radius (map px). In the hallway's 6 px corridors this leaves 1.5 px "
        "either side: enough for a 3.6° error over a short corridor, not over a long one, "
        "which is what puts the open loop in the paper's regime of wall hits.",
    )
    turn_rate_deg_s: float = Field(
        360.0,
        gt=0.0,
        le=100000.0,
        description="Fastest rotation toward a new heading (deg/s); the robot drives along its "
        "current heading while it turns.",
    )
    turn_in_place_deg: float = Field(
        0.0,
        ge=0.0,
        le=180.0,
        description="Further than this (deg) from the commanded heading, the robot rotates in "
        "place instead of driving its turning arc (0: always turn first, then drive, so a robot "
        "at a wall never sweeps into it while turning away).",
    )
    max_speed: float = Field(
        20.0, gt=0.0, le=1000.0, description="Commanded speeds are clipped to this (px/s)."
    )
    follow_updates: bool = Field(
        True,
        description="Also steer by pointing_updated events while the arm is up (live "
        "steering); off: each gesture's heading and speed as first recognised.",
    )
    sensor_range: float = Field(
        80.0, gt=0.0, le=10000.0, description="Feedback: range of the simulated range rays (px)."
    )
    scan_rays: int = Field(
        72,
        ge=8,
        le=3600,
        description="Feedback: rays in the all-round scan that finds the corridor openings at a "
        "decision point.",
    )
    corridor_tolerance_deg: float = Field(
        45.0,
        gt=0.0,
        le=90.0,
        description="Feedback: a pointed heading selects the open corridor nearest to it if "
        "within this angle; otherwise the robot keeps its corridor and takes the choice at "
        "the next junction.",
    )
    centering_gain: float = Field(
        1.5,
        ge=0.0,
        le=100.0,
        description="Feedback: steering (rad per px of offset, through atan) toward the "
        "corridor's centre line.",
    )
    max_correction_deg: float = Field(
        30.0,
        ge=0.0,
        le=90.0,
        description="Feedback: largest steering away from the corridor axis (deg).",
    )
    slow_clearance: float = Field(
        0.6,
        ge=0.0,
        le=100.0,
        description="Feedback: closer than this (px) to a side wall, the speed is scaled down "
        "in proportion.",
    )
    min_gap: float = Field(
        0.05,
        ge=0.0,
        le=10.0,
        description="Feedback: the gap (px) the controller always keeps to every wall.",
    )
    decel: float = Field(
        4.0,
        gt=0.0,
        le=1000.0,
        description="Feedback: braking (px/s²) when approaching a junction's centre.",
    )
    align_deg: float = Field(
        10.0,
        gt=0.0,
        le=90.0,
        description="Feedback: at a turn the robot rotates in place until within this of the "
        "new corridor's axis.",
    )
    virtual_error_mean_deg: float = Field(
        3.59,
        ge=0.0,
        le=90.0,
        description="Virtual operator: mean absolute pointing error (deg; paper Table 1: 3.59).",
    )
    virtual_error_sd_deg: float = Field(
        2.18,
        ge=0.0,
        le=90.0,
        description="Virtual operator: sd of the absolute pointing error (deg; paper: 2.18).",
    )
    virtual_reaction_s: float = Field(
        0.6,
        ge=0.0,
        le=10.0,
        description="Virtual operator: mean delay (s) before reacting to a stopped robot.",
    )
    virtual_timing_sd_s: float = Field(
        0.35,
        ge=0.0,
        le=10.0,
        description="Virtual operator: sd (s) of the timing of a gesture made ahead of a "
        "corner (a person's anticipation is imperfect).",
    )
    virtual_speed_hand_m: float = Field(
        0.3,
        ge=-2.0,
        le=2.0,
        description="Virtual operator: the speed hand's height above the head (m), read "
        "through equation 2 (0.3 m, about the highest a medium-sized body reaches, gives "
        "3.25 px/s with the default speed range).",
    )
    virtual_lookahead: float = Field(
        10.0,
        gt=0.0,
        le=1000.0,
        description="Virtual operator: a stopped robot is pointed at the centre line this far "
        "(px) ahead; each retry from the same spot aims at 0.6 of the last distance, steeper.",
    )
    virtual_frame_rate_hz: float = Field(
        30.0,
        ge=1.0,
        le=240.0,
        description="Virtual operator: skeleton frames per second fed to the recognizer; the "
        "simulator steps once per frame.",
    )
    trial_time_limit_s: float = Field(
        400.0,
        gt=0.0,
        le=100000.0,
        description="A trial that has not reached the goal by then fails.",
    )


class PointbotConfig(_Section):
    """Every tunable of pointbot, grouped by the part of the system it tunes."""

    preset: PresetName | Literal["custom"] = Field(
        "robust", description="Which preset the detection and filter values came from."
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
