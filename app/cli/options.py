"""Options shared by several commands: how a command builds its one config model."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer
from pydantic import ValidationError

from app.config import PRESETS, PointbotConfig
from app.validation import validation_message

PresetOption = Annotated[
    str | None,
    typer.Option("--preset", help="Detection preset: robust (default) or paper (the paper alone)."),
]
ConfigOption = Annotated[
    Path | None,
    typer.Option(
        "--config",
        help="JSON config file (a partial config over the defaults).",
        exists=True,
        dir_okay=False,
    ),
]
SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        help="Override one config value, e.g. --set detection.hold_s=0.8 (repeatable).",
    ),
]


def build_config(
    config_file: Path | None = None, preset: str | None = None, overrides: list[str] | None = None
) -> PointbotConfig:
    """Defaults, then the config file, then the preset, then each ``--set``; validated once."""
    try:
        config = PointbotConfig.load(config_file) if config_file else PointbotConfig()
        if preset is not None:
            if preset not in PRESETS:
                raise typer.BadParameter(
                    f"unknown preset {preset!r}; expected one of {', '.join(PRESETS)}",
                    param_hint="--preset",
                )
            config = config.with_preset(preset)  # type: ignore[arg-type]
        for item in overrides or []:
            config = config.patched(_override(item))
    except ValidationError as error:
        raise typer.BadParameter(validation_message(error), param_hint="config") from None
    except (OSError, ValueError) as error:
        raise typer.BadParameter(str(error), param_hint="--config") from None
    return config


def _override(item: str) -> dict[str, Any]:
    key, sep, raw = item.partition("=")
    if not sep or not key:
        raise typer.BadParameter(f"expected KEY=VALUE, got {item!r}", param_hint="--set")
    try:
        value: Any = json.loads(raw)
    except json.JSONDecodeError:
        value = raw
    patch: dict[str, Any] = {}
    node = patch
    parts = key.split(".")
    for part in parts[:-1]:
        node = node.setdefault(part, {})
    node[parts[-1]] = value
    return patch
