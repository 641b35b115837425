"""How fast the hallway experiment runs: CPU seconds for 10 trials, and the simulator alone.

The issue's target is 10 trials of either controller in under 10 s of CPU on one core; the
figures are process CPU time, so a busy machine does not inflate them. ``step_us`` isolates the
simulator (no operator, no recognizer): one step of each controller along the hallway with
scripted commands, which is what the live server pays per frame.
"""

from __future__ import annotations

import itertools
import time
from typing import Any

from app.config import PointbotConfig, RobotConfig
from app.pipeline.events import Waiting
from app.robot_sim.experiment import run_experiment
from app.robot_sim.geometry import vector_heading
from app.robot_sim.map import load_map
from app.robot_sim.simulation import Simulation

TRIALS = 10


def _step_cost_us(controller: str) -> float:
    """Mean CPU µs per 30 Hz step of a moving robot with scripted commands.

    feedback drives the whole hallway, commanded at each junction; open-loop drives back and
    forth along the first corridor (it would need an operator to take the corners).
    """
    hallway = load_map()
    headings = [vector_heading(b - a) for a, b in itertools.pairwise(hallway.path)]
    sim = Simulation(hallway, RobotConfig(), controller=controller)  # type: ignore[arg-type]
    leg, steps = 0, 0
    sim.command(headings[0], 3.0)
    start = time.process_time()
    while not sim.done and steps < 3000:
        if controller == "open-loop" and steps % 60 == 0:
            sim.command(90.0 if (steps // 60) % 2 == 0 else 270.0, 3.0)
        for notice in sim.step(1.0 / 30.0):
            if isinstance(notice, Waiting) and leg + 1 < len(headings):
                leg += 1
                sim.command(headings[leg], 3.0)
        steps += 1
    return (time.process_time() - start) / steps * 1e6


def bench_sim() -> dict[str, Any]:
    hallway = load_map()
    config = PointbotConfig()
    results: dict[str, Any] = {"trials": TRIALS}
    for controller in ("open-loop", "feedback"):
        start = time.process_time()
        outcome = run_experiment(hallway, config, TRIALS, seed=0, controller=controller)
        cpu = time.process_time() - start
        frames = sum(t["frames"] for t in outcome["trials"])
        simulated = sum(t["elapsed_s"] for t in outcome["trials"])
        results[controller] = {
            "cpu_s_10_trials": round(cpu, 3),
            "within_target_10s": cpu < 10.0,
            "frames": frames,
            "frames_per_cpu_s": round(frames / cpu, 1),
            "realtime_factor": round(simulated / cpu, 1),
            "step_us": round(_step_cost_us(controller), 1),
            "mean": outcome["mean"],
        }
    return results
