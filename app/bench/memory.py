"""Memory: resident set size after a 10-minute simulated run versus after 1 minute.

A long-running server must not grow with its run time: every history (events, trails, filter
state, per-body tracks) has to be bounded. The check runs the pipeline as the server composes
it: the virtual operator's synthetic frames (the hallway operator, who points the robot
down the hallway again and again) → :class:`~app.live.runtime.Runtime` (recognizer, event bus,
snapshots) → the robot simulation, faster than real time. Where the runtime is not available it
falls back to recognizer → simulation directly and says so in ``"pipeline"``.

Each run length is measured in a fresh interpreter (``python -m app.bench.memory --seconds N``),
so one run's garbage cannot inflate the other's figure; the child reports VmRSS from
``/proc/self/status`` after a full garbage collection, and its peak (VmHWM).
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from app.config import PointbotConfig
from app.device.source import SourceStatus
from app.pipeline.skeleton import Frame

FPS = 30.0


def _status_mb(key: str) -> float | None:
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith(f"{key}:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return None


def rss_mb() -> float:
    """Current resident set size (MB) from /proc; the peak where /proc is absent."""
    value = _status_mb("VmRSS")
    return value if value is not None else peak_rss_mb()


def peak_rss_mb() -> float:
    """This process's RSS high-water mark (MB).

    VmHWM, not ``ru_maxrss``: on Linux ``ru_maxrss`` survives ``exec``, so a child started from
    a big parent would report the parent's peak as its own.
    """
    value = _status_mb("VmHWM")
    if value is not None:
        return value
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak / (1024.0 * 1024.0) if sys.platform == "darwin" else peak / 1024.0


class _Pipeline:
    """Frames in, robot stepped; rebuilds the operator whenever the robot reaches the goal."""

    def __init__(self, config: PointbotConfig, seed: int, recordings_dir: Path) -> None:
        from app.robot_sim.map import load_map
        from app.robot_sim.operator import HallwayOperator

        self._operator_type = HallwayOperator
        self.config = config
        self.rng = np.random.default_rng(seed)
        self.trials = 0
        self.events = 0
        try:
            from app.live.robot_link import SimulationLink
            from app.live.runtime import Runtime

            self.link = SimulationLink(config, load_map())
            self.runtime: Any = Runtime(
                config, source=_NoSource(), robot=self.link, recordings_dir=recordings_dir
            )
            self.sim = self.link.sim
            self.kind = "runtime"
        except ImportError:
            from app.pipeline.recognizer import Recognizer
            from app.robot_sim.simulation import Simulation

            self.runtime = None
            self.recognizer = Recognizer(config)
            self.sim = Simulation(load_map(), config.robot)
            self.kind = "direct"
        self.operator = HallwayOperator(self.sim, config, self.rng)

    def step(self, t: float) -> None:
        frame: Frame = self.operator.frame(t)
        if self.runtime is not None:
            self.events += len(self.runtime.process_frame(frame))
        else:
            events = self.recognizer.process(frame)
            self.events += len(events)
            self.sim.step(1.0 / FPS, events)
            self.sim.state()  # what a view would ask for every frame
        if self.sim.done:
            self.trials += 1
            if self.runtime is not None:
                self.runtime.reset_robot()
            else:
                self.sim.reset()
            self.operator = self._operator_type(self.sim, self.config, self.rng)


class _NoSource:
    """The runtime's loop thread is never started: frames are pushed by the benchmark."""

    name = "bench"

    def start(self) -> None: ...

    def stop(self) -> None: ...

    def read(self, timeout: float | None = None) -> Frame | None:
        return None

    def status(self) -> SourceStatus:
        return SourceStatus(name=self.name, connected=False)


def run(seconds: float, seed: int = 0, checkpoint_s: float = 60.0) -> dict[str, Any]:
    """Runs the pipeline for ``seconds`` of simulated time; RSS at every checkpoint and the end."""
    with tempfile.TemporaryDirectory(prefix="pointbot-mem-") as tmp:
        pipeline = _Pipeline(PointbotConfig(), seed, Path(tmp))
        frames = round(seconds * FPS)
        every = max(1, round(checkpoint_s * FPS))
        checkpoints: list[float] = []
        start = time.perf_counter()
        for k in range(frames):
            pipeline.step(k / FPS)
            if (k + 1) % every == 0:
                gc.collect()
                checkpoints.append(round(rss_mb(), 2))
        wall = time.perf_counter() - start
        gc.collect()
        return {
            "seconds": seconds,
            "frames": frames,
            "rss_mb": round(rss_mb(), 2),
            "peak_mb": round(peak_rss_mb(), 2),
            "rss_by_checkpoint_mb": checkpoints,
            "pipeline": pipeline.kind,
            "trials_completed": pipeline.trials,
            "events": pipeline.events,
            "wall_s": round(wall, 2),
        }


def run_in_subprocess(seconds: float, seed: int = 0, timeout_s: float = 600.0) -> dict[str, Any]:
    """:func:`run` in a fresh interpreter, so runs do not share a heap."""
    root = str(Path(__file__).resolve().parents[2])
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (root, env.get("PYTHONPATH")) if p)
    completed = subprocess.run(
        [sys.executable, "-m", "app.bench.memory", "--seconds", str(seconds), "--seed", str(seed)],
        capture_output=True,
        text=True,
        env=env,
        timeout=timeout_s,
        check=False,
    )
    if completed.returncode != 0:
        raise RuntimeError(f"memory benchmark child failed: {completed.stderr.strip()[-2000:]}")
    return json.loads(completed.stdout)


def bench_memory(short_s: float = 60.0, long_s: float = 600.0) -> dict[str, Any]:
    """``{"rss_1min_mb", "rss_10min_mb", "growth_mb", ...}`` from two fresh interpreters."""
    short = run_in_subprocess(short_s)
    long = run_in_subprocess(long_s)
    growth = long["rss_mb"] - short["rss_mb"]
    return {
        "rss_1min_mb": short["rss_mb"],
        "rss_10min_mb": long["rss_mb"],
        "growth_mb": round(growth, 2),
        "growth_per_min_mb": round(growth / max((long_s - short_s) / 60.0, 1e-9), 3),
        "peak_10min_mb": long["peak_mb"],
        "rss_by_minute_10min_run_mb": long["rss_by_checkpoint_mb"],
        "pipeline": long["pipeline"],
        "trials_completed_10min": long["trials_completed"],
        "events_10min": long["events"],
        "speedup_vs_realtime": round(long_s / long["wall_s"], 1) if long["wall_s"] > 0 else None,
        "short_s": short_s,
        "long_s": long_s,
    }


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="One memory-benchmark run (a child process).")
    parser.add_argument("--seconds", type=float, required=True)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    print(json.dumps(run(args.seconds, args.seed)))


if __name__ == "__main__":
    main()
