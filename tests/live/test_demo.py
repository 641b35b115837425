"""The demo source through the real pipeline: the virtual operator, ghosts and passers-by."""

from __future__ import annotations

from app.config import PointbotConfig
from app.live.demo import DemoSource, demo_restart_hook
from app.live.robot_link import SimulationLink
from app.live.runtime import Runtime


def _demo(tmp_path) -> tuple[Runtime, DemoSource]:
    config = PointbotConfig()
    link = SimulationLink(config)
    source = DemoSource(config, link.sim, realtime=False, seed=3)
    runtime = Runtime(config, source, link, source_name="synthetic", recordings_dir=tmp_path)
    runtime.add_frame_hook(demo_restart_hook(runtime, source, after_s=1.0))
    source.start()
    return runtime, source


def _run(runtime: Runtime, source: DemoSource, frames: int) -> list[dict]:
    events = []
    for _ in range(frames):
        events += runtime.process_frame(source.read())
    return events


def test_the_virtual_operator_steers_the_robot_to_the_goal_and_the_demo_restarts(tmp_path):
    runtime, source = _demo(tmp_path)
    _run(runtime, source, 30 * 150)
    events = runtime.bus.since(0, 100_000)
    kinds = [e["type"] for e in events]
    assert kinds.count("goal_reached") >= 1
    first_goal = kinds.index("goal_reached")
    assert kinds[:first_goal].count("pointing_started") >= 10  # one per corner at least
    assert "robot_reset" in kinds[first_goal:]  # restarted 1 s after the goal
    assert {e["body_id"] for e in events if e["type"] == "pointing_started"} == {"operator"}


def test_ghosts_are_rejected_and_passers_by_do_not_take_over(tmp_path):
    runtime, source = _demo(tmp_path)
    source.set_mode("manual")
    _run(runtime, source, 5)
    source.add_ghost()
    source.add_passer_by()
    _run(runtime, source, 10)
    bodies = {b.id: b for b in runtime.snapshot.recognizer.bodies}
    assert bodies["noise-1"].rejected is not None
    assert bodies["passer-1"].rejected is None and not bodies["passer-1"].is_operator
    source.point()
    events = _run(runtime, source, 90)
    started = [e for e in events if e["type"] == "pointing_started"]
    assert [e["body_id"] for e in started] == ["operator"]
    _run(runtime, source, 120)
    ids = {b.id for b in runtime.snapshot.recognizer.bodies if not b.stale}
    assert "noise-1" not in ids  # the ghost is gone after 3 s
    assert source.status().detail["mode"] == "manual"
