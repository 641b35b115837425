"""The one source registry and the one ``--source`` grammar every command uses.

``NAME`` or ``NAME:ARGUMENT``::

    synthetic            a synthetic person you steer with the GUI's controls; with a simulated
                         robot (pointbot serve) a virtual operator guides it until you take over
    synthetic:manual     the synthetic person without the virtual operator
    scenario:NAME        a scripted synthetic scene (scenario alone: the default scene)
    replay:FILE          a recording (.jsonl frames or NTU .skeleton); a bare path works too
    ingest               frames pushed to a running server (POST /api/frames, WS /ws/frames)
    azure-kinect         the Azure Kinect body tracker (the ``azure`` extra)

A new source is one :class:`SourceEntry` in :data:`SOURCES`: its name, the class that opens it
(imported only when opened, so optional extras stay optional), what its argument means and which
of the common options (pacing, noise, seed) it takes. :func:`open_source` and
:func:`parse_source_spec` follow from the table.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from app.device.recordings import RECORDING_SUFFIXES
from app.device.source import FrameSource


@dataclass(frozen=True, slots=True)
class SourceEntry:
    """One kind of source, as every command knows it."""

    name: str
    factory: str
    """``"module:Class"``, imported when the source is opened."""
    summary: str
    argument: str | None = None
    """The option the part after ``NAME:`` sets (``path``, ``scenario``); None: no argument."""
    argument_required: bool = False
    paced: bool = False
    """Takes ``realtime`` (paced at the stream's rate, or as fast as asked for)."""
    synthetic: bool = False
    """Takes ``noise`` and ``seed``."""
    needs_server: bool = False
    """Fed through a running server (``pointbot record`` refuses it)."""
    serve_options: Mapping[str, Any] = field(default_factory=dict)
    """What the server adds: a replay loops, a scenario loops with sensor noise."""
    with_robot: str | None = None
    """``"module:Class"`` opened instead when a simulated robot is at hand (the demo), called
    with ``config`` and ``sim``."""
    argument_values: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    """Arguments that are words, not an option's value (``synthetic:manual``)."""


SOURCES: dict[str, SourceEntry] = {
    entry.name: entry
    for entry in (
        SourceEntry(
            "synthetic",
            "app.device.synthetic.live:LiveSyntheticSource",
            "a synthetic person you steer with the GUI's controls; with a simulated robot, a "
            "virtual operator guides it until you take over",
            paced=True,
            synthetic=True,
            with_robot="app.live.demo:DemoSource",
            argument_values={"manual": {"guided": False}},
        ),
        SourceEntry(
            "scenario",
            "app.device.synthetic.scenarios:ScenarioSource",
            "a scripted synthetic scene (scenario:NAME)",
            argument="scenario",
            paced=True,
            synthetic=True,
            serve_options={"loop": True, "noise": True},
        ),
        SourceEntry(
            "replay",
            "app.device.replay:ReplaySource",
            "a recording, .jsonl frames or NTU .skeleton (replay:FILE)",
            argument="path",
            argument_required=True,
            paced=True,
            serve_options={"loop": True},
        ),
        SourceEntry(
            "ingest",
            "app.device.ingest:IngestSource",
            "frames pushed to the server (POST /api/frames, WS /ws/frames)",
            needs_server=True,
        ),
        SourceEntry(
            "azure-kinect",
            "app.device.azure_kinect:AzureKinectSource",
            "the Azure Kinect body tracker (pip install 'pointbot[azure]')",
        ),
    )
}

SOURCE_NAMES: tuple[str, ...] = tuple(SOURCES)

#: Names that still work, for what they now are.
ALIASES: dict[str, str] = {"live": "synthetic:manual"}


@dataclass(frozen=True, slots=True)
class SourceSpec:
    """A parsed ``--source``: the entry and the options its argument implies."""

    entry: SourceEntry
    options: dict[str, Any]

    @property
    def name(self) -> str:
        return self.entry.name


def grammar() -> str:
    """A one-line summary of what ``--source`` accepts, for help texts and errors."""
    parts = []
    for entry in SOURCES.values():
        if entry.argument is None:
            parts.append(entry.name)
        elif entry.argument_required:
            parts.append(f"{entry.name}:{entry.argument.upper()}")
        else:
            parts.append(f"{entry.name}[:{entry.argument.upper()}]")
    return ", ".join(parts)


def resolve(spec: str) -> SourceSpec:
    """Parses a ``--source`` value; raises ValueError naming what is accepted."""
    spec = ALIASES.get(spec, spec)
    name, sep, argument = spec.partition(":")
    entry = SOURCES.get(name)
    if entry is None:
        if any(spec.lower().endswith(suffix) for suffix in RECORDING_SUFFIXES):
            return SourceSpec(SOURCES["replay"], {"path": spec})
        raise ValueError(f"unknown source {spec!r}; expected {grammar()} (or a recording's path)")
    if argument in entry.argument_values:
        return SourceSpec(entry, dict(entry.argument_values[argument]))
    if entry.argument is None:
        if sep:
            raise ValueError(f"source {name!r} takes no argument, got {spec!r}")
        return SourceSpec(entry, {})
    if not argument:
        if entry.argument_required:
            hint = f"--source {name}:{entry.argument.upper()}"
            raise ValueError(f"{name} needs a file: {hint} (serve also takes --file FILE)")
        return SourceSpec(entry, {})
    return SourceSpec(entry, {entry.argument: argument})


def parse_source_spec(spec: str) -> tuple[str, dict[str, Any]]:
    """``"replay:a.jsonl"`` -> ``("replay", {"path": "a.jsonl"})``."""
    parsed = resolve(spec)
    return parsed.name, parsed.options


def open_source(name: str, *, robot: Any = None, config: Any = None, **options: Any) -> FrameSource:
    """Opens (but does not start) a source by name with its options.

    ``robot`` (a :class:`~app.robot_sim.simulation.Simulation`) and ``config`` are for sources
    that work with the simulated robot: ``synthetic`` then is the guided demo, unless
    ``guided=False``. Options a source does not take raise TypeError from its class.
    """
    entry = SOURCES.get(name)
    if entry is None:
        raise ValueError(f"unknown source {name!r}; expected one of {', '.join(SOURCE_NAMES)}")
    guided = options.pop("guided", True)
    if entry.with_robot is not None and (robot is not None or config is not None):
        if not guided:
            robot = None
        return _load(entry.with_robot)(config, robot, **options)
    return _load(entry.factory)(**options)


def open_source_spec(spec: str, **options: Any) -> FrameSource:
    """:func:`open_source` from a ``--source`` string; ``options`` add to what it implies."""
    parsed = resolve(spec)
    return open_source(parsed.name, **{**parsed.options, **options})


def common_options(entry: SourceEntry, *, realtime: bool, noise: bool, seed: int) -> dict[str, Any]:
    """The command-line options an entry takes (pacing; noise and seed for synthetic ones)."""
    options: dict[str, Any] = {}
    if entry.paced:
        options["realtime"] = realtime
    if entry.synthetic:
        options.update(noise=noise, seed=seed)
    return options


def _load(target: str) -> Callable[..., FrameSource]:
    module, _, attribute = target.partition(":")
    return getattr(importlib.import_module(module), attribute)


__all__ = [
    "ALIASES",
    "SOURCES",
    "SOURCE_NAMES",
    "SourceEntry",
    "SourceSpec",
    "common_options",
    "grammar",
    "open_source",
    "open_source_spec",
    "parse_source_spec",
    "resolve",
]
