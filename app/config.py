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
from app.detection_config import DetectionConfig
from app.network_config import HubConfig, NetworkConfig
from app.robot_config import RobotConfig

LevelMode = Literal["auto", "config", "off"]
PresetName = Literal["robust", "paper"]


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
    source: SourceConfig = Field(default_factory=SourceConfig)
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
