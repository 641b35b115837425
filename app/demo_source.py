"""The live demo's synthetic source: a virtual operator guides the robot, or you steer by hand.

This is the server's adapter over issue 3's synthetic humans and issue 4's
:class:`~app.robot_sim.operator.HallwayOperator`: in ``auto`` mode the operator watches the
simulated robot and points at the hallway's next corner (its skeleton frames go through the real
recognizer); the GUI's source controls switch to ``manual`` mode, where a button performs one
gesture at the chosen heading, arm and speed-hand height. Passers-by walk through the view (the
recognizer must ignore them) and the sensor noise can be turned up, both live.

Frames come on the ``k / fps`` grid, paced in real time by :class:`~app.device.source.PulledSource`
(or as fast as asked for with ``realtime=False``, for tests and benchmarks). All generation
happens inside :meth:`read`, on the pipeline thread that also steps the robot, so the operator
sees a consistent robot; controls from other threads are queued under a lock.
"""

from __future__ import annotations

import math
import threading
from collections import deque
from typing import Any, Literal

import numpy as np

from app.config import PointbotConfig
from app.device.source import PulledSource
from app.device.synthetic import (
    BODY_PRESETS,
    Placement,
    SensorModel,
    SensorNoise,
    SyntheticPerson,
    VirtualOperator,
    Walk,
)
from app.pipeline.skeleton import Body, Frame
from app.robot_sim.operator import HallwayOperator
from app.robot_sim.simulation import Simulation

Mode = Literal["auto", "manual"]
ArmChoice = Literal["auto", "left", "right"]

#: Where passers-by walk: across the view, behind the operator (camera x, z in metres).
PASSER_PATH = ((-3.0, 3.4), (3.0, 3.4))
MAX_PASSERS = 4


class DemoSource(PulledSource):
    """A synthetic scene around one operator; see the module docstring."""

    def __init__(
        self,
        config: PointbotConfig | None = None,
        sim: Simulation | None = None,
        *,
        fps: float = 30.0,
        noise: float = 1.0,
        seed: int = 0,
        realtime: bool = True,
        **pacing: Any,
    ) -> None:
        super().__init__("synthetic", realtime=realtime, **pacing)
        self.config = config or PointbotConfig()
        self.sim = sim
        self.fps = fps
        self.seed = seed
        self._k = 0
        self._controls: deque[tuple[str, Any]] = deque()
        self._controls_lock = threading.Lock()
        self.mode: Mode = "auto" if sim is not None else "manual"
        self.noise_level = float(noise)
        self._sensor = self._make_sensor(self.noise_level)
        self._rng = np.random.default_rng(seed)
        self._guide: HallwayOperator | None = None
        self._guide_sim_t = -math.inf
        self._manual = VirtualOperator(fps=fps, tolerance_m=self.config.detection.tolerance_m)
        self._manual_queue: deque[Frame] = deque()
        self._passers: list[tuple[SyntheticPerson, Walk, float]] = []
        self._passer_count = 0
        self.gestures = 0
        # Manual settings, shown and edited by the GUI.
        self.heading_deg = 0.0
        self.arm: ArmChoice = "auto"
        self.speed_hand_m = 0.0

    # ---- controls (any thread) ---------------------------------------------------------------

    def control(self, action: str, value: Any = None) -> None:
        """Queues one control for the next frame: ``mode``, ``point``, ``passer_by``, ``noise``,
        ``heading``, ``arm``, ``speed_hand``."""
        with self._controls_lock:
            self._controls.append((action, value))

    def set_mode(self, mode: Mode) -> None:
        self.control("mode", mode)

    def point(self) -> None:
        """Performs one gesture with the manual settings (switches to manual mode)."""
        self.control("point")

    def add_passer_by(self) -> None:
        self.control("passer_by")

    def set_noise(self, level: float) -> None:
        self.control("noise", float(level))

    # ---- generation (the pipeline thread) ------------------------------------------------------

    def _next(self) -> Frame:
        self._apply_controls()
        t = self._k / self.fps
        self._k += 1
        bodies: list[Body] = []
        bodies.extend(self._operator_frame(t).bodies)
        bodies.extend(self._passer_bodies(t))
        frame = Frame(t, tuple(bodies))
        if self._sensor is not None:
            noisy = self._sensor.apply(frame)
            # A dropped frame would stall pacing; deliver the clean one instead of a gap.
            return noisy if noisy is not None else frame
        return frame

    def _operator_frame(self, t: float) -> Frame:
        if self.mode == "auto" and self.sim is not None:
            if self._guide is None or self.sim.t < self._guide_sim_t:
                self._guide = HallwayOperator(self.sim, self.config, self._rng)
            self._guide_sim_t = self.sim.t
            return self._guide.frame(t)
        if self._manual_queue:
            return self._manual_queue.popleft()
        return self._manual.idle(1.0 / self.fps, t)[0]

    def _passer_bodies(self, t: float) -> list[Body]:
        bodies = []
        alive = []
        for person, walk, t0 in self._passers:
            if t - t0 < walk.duration_s:
                bodies.append(person.body(walk, t - t0, t))
                alive.append((person, walk, t0))
        self._passers = alive
        return bodies

    def _apply_controls(self) -> None:
        with self._controls_lock:
            controls = list(self._controls)
            self._controls.clear()
        for action, value in controls:
            if action == "mode":
                self.mode = "auto" if value == "auto" and self.sim is not None else "manual"
                self._manual_queue.clear()
                self._guide = None
            elif action == "heading":
                self.heading_deg = float(value) % 360.0
            elif action == "arm":
                self.arm = value if value in ("left", "right") else "auto"
            elif action == "speed_hand":
                self.speed_hand_m = float(value)
            elif action == "point":
                self._start_manual_gesture()
            elif action == "passer_by" and len(self._passers) < MAX_PASSERS:
                self._add_passer()
            elif action == "noise":
                self.noise_level = max(0.0, float(value))
                self._sensor = self._make_sensor(self.noise_level)

    def _start_manual_gesture(self) -> None:
        self.mode = "manual"
        self._guide = None
        t0 = self._k / self.fps
        rendered = self._manual.point(
            self.heading_deg,
            t0=t0,
            arm=None if self.arm == "auto" else self.arm,
            speed_hand_height_m=self.speed_hand_m,
            hold_s=max(1.8, self.config.detection.hold_s + 0.8),
        )
        self._manual_queue = deque(rendered.frames)
        self.gestures += 1

    def _add_passer(self) -> None:
        self._passer_count += 1
        start, end = PASSER_PATH if self._passer_count % 2 else PASSER_PATH[::-1]
        shape = BODY_PRESETS[("small", "tall", "medium", "broad")[self._passer_count % 4]]
        person = SyntheticPerson(
            body_id=f"passer-{self._passer_count}",
            shape=shape,
            placement=Placement(x_m=start[0], z_m=start[1]),
        )
        self._passers.append((person, Walk(start, end, speed_m_s=0.9), self._k / self.fps))

    def _make_sensor(self, level: float) -> SensorModel | None:
        if level <= 0:
            return None
        return SensorModel(SensorNoise().scaled(level), seed=self.seed)

    def _detail(self) -> dict[str, Any]:
        return {
            "mode": self.mode,
            "noise": self.noise_level,
            "passers_by": len(self._passers),
            "manual_gestures": self.gestures,
            "heading_deg": self.heading_deg,
            "arm": self.arm,
            "speed_hand_m": self.speed_hand_m,
        }


def demo_restart_hook(runtime: Any, source: DemoSource, after_s: float = 6.0) -> Any:
    """A frame hook that starts the demo run over a while after the robot reached the goal.

    Only in ``auto`` mode: whoever steers by hand decides for themselves when to reset.
    """
    reached_at: list[float | None] = [None]

    def hook(snapshot: Any) -> None:
        robot = snapshot.robot
        if source.mode != "auto" or robot is None or not robot.get("goal_reached"):
            reached_at[0] = None
            return
        if reached_at[0] is None:
            reached_at[0] = snapshot.t
        elif snapshot.t is not None and snapshot.t - reached_at[0] >= after_s:
            reached_at[0] = None
            for event in runtime.robot.reset():
                runtime.bus.publish(event)

    return hook
