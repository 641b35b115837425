"""Config fields bound to viser GUI inputs, both ways, through the runtime.

A control's change becomes a config patch (validated like a REST PATCH; a refused value springs
back and the browser gets a notification saying why), and every config change, from wherever it
came, is written back to every bound control. Server-side assignments also fire viser's update
callbacks (with no client), which the binding ignores, so nothing loops. Slider ranges and hover
hints come from the config model's ``Field`` bounds and descriptions.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

import viser
from annotated_types import Ge, Gt, Le, Lt
from pydantic import BaseModel, ValidationError

from app.config import PointbotConfig
from app.live.runtime import Runtime, nest
from app.validation import validation_message


def field_info(path: str) -> tuple[float | None, float | None, str, Any]:
    """(lower bound, upper bound, description, annotation) of a dotted config field."""
    model: type[BaseModel] = PointbotConfig
    *sections, name = path.split(".")
    for section in sections:
        model = model.model_fields[section].annotation  # type: ignore[assignment]
    info = model.model_fields[name]
    lo = hi = None
    for meta in info.metadata:
        if isinstance(meta, Ge):
            lo = float(meta.ge)  # type: ignore[arg-type]
        elif isinstance(meta, Gt):
            lo = float(meta.gt)  # type: ignore[arg-type]
        elif isinstance(meta, Le):
            hi = float(meta.le)  # type: ignore[arg-type]
        elif isinstance(meta, Lt):
            hi = float(meta.lt)  # type: ignore[arg-type]
    return lo, hi, info.description or "", info.annotation


def config_value(config: PointbotConfig, path: str) -> Any:
    value: Any = config
    for part in path.split("."):
        value = getattr(value, part)
    return value


class ConfigBindings:
    """Dotted config paths bound to GUI inputs, kept equal to the runtime's config."""

    def __init__(self, runtime: Runtime) -> None:
        self.runtime = runtime
        self.handles: dict[str, Any] = {}
        self._lock = threading.Lock()
        runtime.on_config(self._config_changed)

    def bind(self, path: str, handle: Any, cast: Callable[[Any], Any] = lambda v: v) -> Any:
        self.handles[path] = handle

        @handle.on_update
        def _(event: viser.GuiEvent) -> None:
            if event.client is None:  # our own write-back (see the module docstring)
                return
            value = cast(handle.value)
            if config_value(self.runtime.config, path) == value:
                return
            try:
                self.runtime.patch_config(nest(path, value), origin="gui")
            except ValidationError as error:
                problem = validation_message(error)
                self.runtime.input_errors.count("config", problem)
                handle.value = config_value(self.runtime.config, path)
                event.client.add_notification(
                    title=f"{path} refused", body=problem, auto_close_seconds=5.0, color="red"
                )

        return handle

    def sync(self, config: PointbotConfig) -> None:
        with self._lock:
            for path, handle in self.handles.items():
                value = config_value(config, path)
                if handle.value != value:
                    handle.value = value

    def _config_changed(self, config: PointbotConfig, origin: str) -> None:
        self.sync(config)


def slider(
    gui: viser.GuiApi,
    bindings: ConfigBindings,
    path: str,
    label: str,
    step: float,
    lo: float | None = None,
    hi: float | None = None,
) -> Any:
    """A slider over the field's bounds (or a narrower display range), with its description."""
    f_lo, f_hi, description, _ = field_info(path)
    lo = f_lo if lo is None else lo
    hi = f_hi if hi is None else hi
    assert lo is not None and hi is not None, path
    value = float(config_value(bindings.runtime.config, path))
    handle = gui.add_slider(
        label,
        min=lo,
        max=hi,
        step=step,
        initial_value=min(max(value, lo), hi),
        hint=description,
    )
    return bindings.bind(path, handle, float)


def checkbox(gui: viser.GuiApi, bindings: ConfigBindings, path: str, label: str) -> Any:
    _, _, description, _ = field_info(path)
    value = bool(config_value(bindings.runtime.config, path))
    return bindings.bind(path, gui.add_checkbox(label, value, hint=description), bool)


def dropdown(
    gui: viser.GuiApi, bindings: ConfigBindings, path: str, label: str, options: tuple[str, ...]
) -> Any:
    _, _, description, _ = field_info(path)
    value = str(config_value(bindings.runtime.config, path))
    handle = gui.add_dropdown(label, options, initial_value=value, hint=description)
    return bindings.bind(path, handle, str)
