"""The paper's navigation experiment (Table 3), end to end and faster than real time.

One trial: a virtual operator (:mod:`~app.robot_sim.operator`) watches the map and points; its
synthetic skeleton frames go through the real :class:`~app.pipeline.recognizer.Recognizer`; the
events steer the :class:`~app.robot_sim.simulation.Simulation`, stepped once per frame on a
simulated clock. A trial ends at the goal or at ``robot.trial_time_limit_s``.

Everything random (aim errors, reaction times, anticipation) comes from one generator seeded by
``(seed, trial index)``, so a seed reproduces the same trials exactly, and trial ``i`` does not
depend on how many trials run.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from app.config import PointbotConfig
from app.pipeline.recognizer import Recognizer
from app.robot_sim.controllers import ControllerName
from app.robot_sim.map import HallwayMap
from app.robot_sim.operator import HallwayOperator
from app.robot_sim.simulation import Simulation

#: The per-trial numbers, in the order they are printed.
RESULT_KEYS: tuple[str, ...] = (
    "completion_time_s",
    "gestures",
    "wall_hits",
    "success",
    "path_length",
    "avg_speed",
)


@dataclass(frozen=True, slots=True)
class TrialResult:
    """One trial's Table 3 row (``completion_time_s`` is None when the goal was not reached)."""

    trial: int
    seed: int
    controller: str
    completion_time_s: float | None
    gestures: int
    wall_hits: int
    success: bool
    path_length: float
    avg_speed: float
    elapsed_s: float
    commands: int
    frames: int

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


def run_trial(
    hallway: HallwayMap,
    config: PointbotConfig,
    seed: int,
    trial: int = 0,
    controller: ControllerName | None = None,
) -> TrialResult:
    """Runs one seeded trial to the goal or the time limit."""
    name: ControllerName = controller or config.robot.controller
    sim = Simulation(hallway, config.robot, controller=name)
    recognizer = Recognizer(config)
    operator = HallwayOperator(sim, config, np.random.default_rng([seed, trial]))
    fps = config.robot.virtual_frame_rate_hz
    dt = 1.0 / fps
    limit_frames = int(np.ceil(config.robot.trial_time_limit_s * fps))
    frame_index = 0
    while not sim.done and frame_index < limit_frames:
        t = frame_index / fps
        events = recognizer.process(operator.frame(t))
        sim.step(dt, events)
        frame_index += 1
    m = sim.metrics()
    return TrialResult(
        trial=trial,
        seed=seed,
        controller=name,
        completion_time_s=m.completion_time_s,
        gestures=m.gestures,
        wall_hits=m.wall_hits,
        success=m.success,
        path_length=m.path_length,
        avg_speed=m.avg_speed,
        elapsed_s=m.elapsed_s,
        commands=m.commands,
        frames=frame_index,
    )


def summarize(results: list[TrialResult]) -> dict[str, Any]:
    """Means over trials; completion time and average speed over the successful ones only."""
    done = [r for r in results if r.success]

    def mean(values: list[float]) -> float | None:
        return float(np.mean(values)) if values else None

    return {
        "completion_time_s": mean([r.completion_time_s for r in done if r.completion_time_s]),
        "gestures": mean([r.gestures for r in results]),
        "wall_hits": mean([r.wall_hits for r in results]),
        "success": mean([float(r.success) for r in results]),
        "path_length": mean([r.path_length for r in results]),
        "avg_speed": mean([r.avg_speed for r in done]),
        "trials": len(results),
    }


def run_experiment(
    hallway: HallwayMap,
    config: PointbotConfig,
    trials: int,
    seed: int = 0,
    controller: ControllerName | None = None,
    on_trial: Callable[[TrialResult], None] | None = None,
) -> dict[str, Any]:
    """``trials`` seeded trials; returns ``{"trials": [...], "mean": {...}}`` (JSON-able)."""
    if trials < 1:
        raise ValueError(f"trials must be at least 1, got {trials}")
    results = []
    for index in range(trials):
        result = run_trial(hallway, config, seed, index, controller)
        results.append(result)
        if on_trial is not None:
            on_trial(result)
    return {"trials": [r.to_json() for r in results], "mean": summarize(results)}
