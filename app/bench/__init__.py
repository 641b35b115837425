"""Benchmarks behind ``pointbot bench``: each is a function returning a JSON-ready dict.

Register a benchmark in :data:`BENCHMARKS` under the key its results appear under in
``pointbot bench --json``. Imports happen lazily so one benchmark's heavy dependencies (a server,
a browser) do not slow the others.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

#: key -> "module:function"; the function takes no arguments and returns a dict.
BENCHMARKS: dict[str, str] = {
    "recognizer": "app.bench.recognizer:bench_recognizer",
    "replay": "app.bench.replay:bench_replay",
    "ingest_latency": "app.bench.ingest:bench_ingest_latency",
    "scene": "app.bench.scene:bench_scene",
    "memory": "app.bench.memory:bench_memory",
    "sim": "app.bench.sim:bench_sim",
    "camera": "app.bench.camera:bench_camera",
    "fanout": "app.bench.fanout:bench_fanout",
    "cli": "app.bench.cli:bench_cli",
    "keepalive": "app.bench.keepalive:bench_keepalive",
    "soak": "app.bench.soak:bench_soak",
}
#: Benchmarks left out of a plain ``pointbot bench`` (they run for minutes): ask with --only.
ON_REQUEST = frozenset({"soak"})


def load(key: str) -> Callable[..., dict[str, Any]]:
    module_name, _, function = BENCHMARKS[key].partition(":")
    return getattr(importlib.import_module(module_name), function)
