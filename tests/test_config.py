"""The one config model: presets as plain values, validated partial patches, files."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from pydantic import ValidationError

from app.config import PRESETS, PointbotConfig, preset_config


def test_defaults_are_the_papers_thresholds() -> None:
    config = PointbotConfig()
    assert config.preset == "robust"
    assert config.detection.tolerance_m == 0.13
    assert config.detection.hold_s == 1.0
    assert (config.speed.v_min, config.speed.v_max) == (1.0, 4.0)
    assert (config.speed.h_min_m, config.speed.h_max_m) == (-0.6, 0.6)
    assert config.detection.ray_method == "shoulder-hand"


def test_paper_preset_turns_every_robustness_check_off() -> None:
    paper = preset_config("paper")
    assert paper.preset == "paper"
    assert not paper.detection.require_extension
    assert not paper.detection.check_spread
    assert not paper.detection.reject_symmetric
    assert not paper.detection.require_tracked_arm
    assert not paper.filter.enabled
    assert not paper.body.check_plausibility
    assert preset_config("robust") == PointbotConfig()


def test_preset_keeps_unrelated_settings() -> None:
    tuned = PointbotConfig().patched({"detection": {"tolerance_m": 0.2}, "speed": {"v_max": 6}})
    paper = tuned.with_preset("paper")
    assert paper.detection.tolerance_m == 0.2
    assert paper.speed.v_max == 6.0
    assert set(PRESETS) == {"robust", "paper"}


def test_patch_errors_name_the_field() -> None:
    with pytest.raises(ValidationError) as info:
        PointbotConfig().patched({"detection": {"hold_s": -1}})
    assert info.value.errors()[0]["loc"] == ("detection", "hold_s")
    with pytest.raises(ValidationError) as info:
        PointbotConfig().patched({"detection": {"holdtime": 1}})
    assert info.value.errors()[0]["loc"] == ("detection", "holdtime")
    with pytest.raises(ValidationError, match="v_min must not exceed v_max"):
        PointbotConfig().patched({"speed": {"v_min": 5.0}})


def test_assignment_is_validated() -> None:
    config = PointbotConfig()
    with pytest.raises(ValidationError):
        config.detection.tolerance_m = 0.0


def test_load_file_with_preset(tmp_path: Path) -> None:
    path = tmp_path / "c.json"
    path.write_text(json.dumps({"preset": "paper", "detection": {"hold_s": 0.7}}))
    config = PointbotConfig.load(path)
    assert config.preset == "paper"
    assert not config.filter.enabled
    assert config.detection.hold_s == 0.7
    path.write_text("[1]")
    with pytest.raises(ValueError, match="must hold a JSON object"):
        PointbotConfig.load(path)


def test_every_field_is_documented() -> None:
    def walk(model: type) -> list[str]:
        missing = []
        for name, field in model.model_fields.items():
            annotation = field.annotation
            if isinstance(annotation, type) and hasattr(annotation, "model_fields"):
                missing += [f"{name}.{m}" for m in walk(annotation)]
            elif not field.description:
                missing.append(name)
        return missing

    assert walk(PointbotConfig) == []
