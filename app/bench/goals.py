"""The targets ``pointbot bench`` checks its figures against, and whether each is met.

Figures of one run are compared with each other (ratios) wherever the machine's speed would
otherwise decide the outcome: the benchmarks run on a shared, noisy machine, and a ratio of two
figures measured minutes apart in the same run says more than either figure alone.
"""

from __future__ import annotations

import operator
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

Results = dict[str, Any]


def figure(results: Results, path: str) -> float | None:
    """The number at a dotted ``path`` in the results, or ``None`` if absent or not a number."""
    value: Any = results
    for key in path.split("."):
        if not isinstance(value, dict) or key not in value:
            return None
        value = value[key]
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value)


def ratio(results: Results, numerator: str, denominator: str) -> float | None:
    top, bottom = figure(results, numerator), figure(results, denominator)
    if top is None or bottom is None or bottom == 0:
        return None
    return top / bottom


@dataclass(frozen=True, slots=True)
class Goal:
    """One target: a figure (or a ratio of two figures of the same run) against a limit."""

    name: str
    """What is compared, as the table and the JSON show it."""
    benchmark: str
    """The benchmark the goal needs (goals of benchmarks not run are left out)."""
    value: Callable[[Results], float | None]
    op: str
    """``"<="``, ``"<"``, ``">="`` or ``">"``."""
    limit: float

    @property
    def target(self) -> str:
        return f"{self.op} {self.limit:g}"

    def check(self, results: Results) -> dict[str, Any] | None:
        """``{"value", "target", "met"}``, or ``None`` when the benchmark did not run."""
        if self.benchmark not in results:
            return None
        value = self.value(results)
        met = None if value is None else bool(_OPS[self.op](value, self.limit))
        return {
            "value": None if value is None else round(value, 4),
            "target": self.target,
            "met": met,
        }


_OPS: dict[str, Callable[[float, float], bool]] = {
    "<=": operator.le,
    "<": operator.lt,
    ">=": operator.ge,
    ">": operator.gt,
}


def _figure(path: str) -> Callable[[Results], float | None]:
    return lambda results: figure(results, path)


def _ratio(numerator: str, denominator: str) -> Callable[[Results], float | None]:
    return lambda results: ratio(results, numerator, denominator)


GOALS: tuple[Goal, ...] = (
    Goal("recognizer.bodies_1.frames_per_s", "recognizer",
         _figure("recognizer.bodies_1.frames_per_s"), ">=", 20_000),
    Goal("recognizer.bodies_1.p99_us", "recognizer",
         _figure("recognizer.bodies_1.p99_us"), "<", 200),
    Goal("recognizer.bodies_6 / bodies_1 frames_per_s", "recognizer",
         _ratio("recognizer.bodies_6.frames_per_s", "recognizer.bodies_1.frames_per_s"),
         ">=", 0.33),
    Goal("replay.frames_per_s / recognizer.bodies_1.frames_per_s", "replay",
         _ratio("replay.frames_per_s", "recognizer.bodies_1.frames_per_s"), ">=", 0.45),
    Goal("ingest_latency.p99_ms", "ingest_latency",
         _figure("ingest_latency.p99_ms"), "<", 10),
    Goal("scene.cpu_share", "scene", _figure("scene.cpu_share"), "<", 0.20),
    Goal("scene.server_cpu_share_no_client / server_cpu_share_without_scene", "scene",
         _ratio("scene.server_cpu_share_no_client", "scene.server_cpu_share_without_scene"),
         "<=", 1.15),
    Goal("cli.help_over_import", "cli", _figure("cli.help_over_import"), "<=", 1.8),
    Goal("memory.growth_mb", "memory", _figure("memory.growth_mb"), "<", 1.0),
    Goal("sim.open-loop.cpu_s_10_trials", "sim", _figure("sim.open-loop.cpu_s_10_trials"),
         "<", 10),
    Goal("sim.feedback.cpu_s_10_trials", "sim", _figure("sim.feedback.cpu_s_10_trials"),
         "<", 10),
)  # fmt: skip

#: Figures with a target of their own, for the table (``path -> goal``).
FIGURE_GOALS: dict[str, Goal] = {goal.name: goal for goal in GOALS if "/" not in goal.name}


def check_goals(results: Results) -> dict[str, dict[str, Any]]:
    """Every goal whose benchmark ran, by name: ``{"value", "target", "met"}``."""
    checked = {goal.name: goal.check(results) for goal in GOALS}
    return {name: outcome for name, outcome in checked.items() if outcome is not None}
