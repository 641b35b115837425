"""Guide the simulated robot down the paper's hotel hallway by pointing, without a server.

    python examples/03_hallway_sim.py --controller open-loop

A virtual operator watches the robot and points at the next corner; its skeleton frames go
through the real recognizer, whose events steer the :class:`~app.robot_sim.Simulation`. This is
one trial of ``pointbot sim``.
"""

from __future__ import annotations

import argparse

import numpy as np

from app.config import PointbotConfig
from app.pipeline import Recognizer, WallHit
from app.robot_sim import HallwayOperator, Simulation, load_map


def main() -> None:
    parser = argparse.ArgumentParser(description="One hallway run steered by pointing.")
    parser.add_argument("--controller", default="feedback", choices=("feedback", "open-loop"))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--minutes", type=float, default=5.0, help="give up after this long")
    args = parser.parse_args()

    config = PointbotConfig().patched({"robot": {"controller": args.controller}})
    sim = Simulation(load_map("hallway"), config)
    operator = HallwayOperator(sim, config, np.random.default_rng(args.seed))
    recognizer = Recognizer(config)
    fps = 30.0
    for k in range(int(args.minutes * 60 * fps)):
        events = recognizer.process(operator.frame(k / fps))
        for notice in sim.step(1.0 / fps, events):
            if isinstance(notice, WallHit):
                print(
                    f"t={notice.t:6.1f} s  wall hit at {notice.point[0]:.0f}, {notice.point[1]:.0f}"
                )
        if sim.done:
            break
    m = sim.state().metrics
    outcome = f"reached the goal in {m.completion_time_s:.1f} s" if m.success else "did not finish"
    print(f"{args.controller}: {outcome}; {m.gestures} gestures, {m.wall_hits} wall hits, "
          f"path {m.path_length:.0f} px, average {m.avg_speed:.2f} px/s")  # fmt: skip


if __name__ == "__main__":
    main()
