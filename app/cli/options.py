"""Options shared by several commands: how a command builds its one config model."""

from __future__ import annotations

import difflib
import json
from pathlib import Path
from typing import Annotated, Any

import typer
from pydantic import BaseModel, ValidationError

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
        raise typer.BadParameter(
            f"expected KEY=VALUE, got {item!r}, e.g. --set detection.hold_s=0.8",
            param_hint="--set",
        )
    _check_key(key.strip())
    key = key.strip()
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


def _check_key(key: str) -> None:
    """Rejects a key that names no setting, suggesting the closest one that does."""
    model: type[BaseModel] = PointbotConfig
    parts = key.split(".")
    for depth, part in enumerate(parts):
        fields = model.model_fields
        if part not in fields:
            prefix = ".".join(parts[:depth])
            names = [f"{prefix}.{name}" if prefix else name for name in fields]
            every = _all_keys()
            close = [k for k in every if k.rsplit(".", 1)[-1] == part]
            close = close or difflib.get_close_matches(key, every, n=1, cutoff=0.6)
            close = close or difflib.get_close_matches(
                f"{prefix}.{part}" if prefix else part, names, n=1, cutoff=0.4
            )
            hint = f"; did you mean {close[0]}?" if close else f"; known: {', '.join(names)}"
            raise typer.BadParameter(f"{key}: no such setting{hint}", param_hint="--set")
        annotation = fields[part].annotation
        is_section = isinstance(annotation, type) and issubclass(annotation, BaseModel)
        if depth < len(parts) - 1:
            if not is_section:
                raise typer.BadParameter(
                    f"{key}: {'.'.join(parts[: depth + 1])} is a value, not a section",
                    param_hint="--set",
                )
            model = annotation  # type: ignore[assignment]
        elif is_section:
            raise typer.BadParameter(
                f"{key}: is a section; set one of its values, e.g. "
                f"{key}.{next(iter(annotation.model_fields))}=...",  # type: ignore[union-attr]
                param_hint="--set",
            )


def _all_keys() -> list[str]:
    """Every settable dotted key, e.g. ``detection.hold_s``."""
    keys: list[str] = []
    for name, field in PointbotConfig.model_fields.items():
        annotation = field.annotation
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            keys.extend(f"{name}.{sub}" for sub in annotation.model_fields)
        else:
            keys.append(name)
    return keys
