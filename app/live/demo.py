"""The live demo's synthetic source: a virtual operator guides the robot, or you steer by hand.

This is the server's adapter over the synthetic humans of :mod:`app.device.synthetic` and the
:class:`~app.robot_sim.operator.HallwayOperator`: in ``auto`` mode the operator watches the
simulated robot and points at the hallway's next corner (its skeleton frames go through the real
recognizer); the GUI's source controls switch to ``manual`` mode, where the
:class:`~app.device.synthetic.live.LiveSyntheticSource` person performs what the controls say:
one gesture, or pointing held while the heading, arm and speed-hand sliders move the arms live,
or an everyday action that is not pointing. Passers-by walk through the view (the recognizer
must ignore them) and the sensor noise can be turned up, both live, in either mode.

Frames come on the ``k / fps`` grid, paced in real time by :class:`~app.device.source.PulledSource`
(or as fast as asked for with ``realtime=False``, for tests and benchmarks). All generation
happens inside :meth:`read`, on the pipeline thread that also steps the robot, so the operator
sees a consistent robot; controls from other threads are queued under a lock.
"""

from __future__ import annotations

import math
import threading
from collections import deque
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from app.config import PointbotConfig
from app.device.interactive import ArmChoice, OperatorMode
from app.device.source import PulledSource
from app.device.synthetic import (
    BODY_PRESETS,
    Placement,
    SensorModel,
    SensorNoise,
    SyntheticPerson,
    Walk,
)
from app.device.synthetic.live import LiveSyntheticSource
from app.device.synthetic.operator import natural_arm
from app.pipeline.skeleton import Body, Frame
from app.robot_sim.operator import HallwayOperator
from app.robot_sim.simulation import Simulation

if TYPE_CHECKING:
    from app.live.runtime import Runtime, Snapshot

Mode = OperatorMode

#: Where passers-by walk: across the view, behind the operator (camera x, z in metres).
PASSER_PATH = ((-3.0, 3.4), (3.0, 3.4))
MAX_PASSERS = 4
#: How long a ghost (noise) skeleton stays in view (s).
GHOST_S = 3.0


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
        self._controls: deque[Callable[[], None]] = deque()
        self._controls_lock = threading.Lock()
        self.mode: Mode = "auto" if sim is not None else "manual"
        self.noise_level = float(noise)
        self._sensor = self._make_sensor(self.noise_level)
        self._rng = np.random.default_rng(seed)
        self._guide: HallwayOperator | None = None
        self._guide_sim_t = -math.inf
        # The manual person: the live synthetic source, stepped by this one (its noise off: the
        # sensor model here applies to every body, with a level instead of on/off).
        self._manual = LiveSyntheticSource(fps=fps, noise=False, seed=seed, realtime=False)
        self._manual.start()
        self.holding = False
        self._passers: list[tuple[SyntheticPerson, Walk, float]] = []
        self._passer_count = 0
        self._ghosts: list[tuple[str, float, np.ndarray]] = []
        self._ghost_count = 0
        self.gestures = 0
        # Manual settings, shown and edited by the GUI.
        self.heading_deg = 0.0
        self.arm: ArmChoice = "auto"
        self.speed_hand_m = 0.0

    # ---- controls (any thread): each is queued and applied before the next frame ---------------

    @property
    def guided(self) -> bool:
        """A virtual operator can guide the robot (there is a simulation to watch)."""
        return self.sim is not None

    def set_mode(self, mode: Mode) -> None:
        """``auto``: the virtual operator points; ``manual``: the controls below do."""
        self._queue(lambda: self._apply_mode(mode))

    def set_heading(self, heading_deg: float) -> None:
        """The map heading the manual person points at (0 = north, clockwise)."""
        self._queue(lambda: self._apply_heading(float(heading_deg)))

    def set_arm(self, arm: ArmChoice) -> None:
        """The pointing arm; ``auto`` picks the natural one for the heading."""
        self._queue(lambda: self._apply_arm(arm))

    def set_speed_hand(self, height_m: float) -> None:
        """The other hand's height minus the head's (H, m): the commanded speed."""
        self._queue(lambda: self._apply_speed_hand(float(height_m)))

    def point(self) -> None:
        """Performs one gesture with the manual settings (switches to manual mode)."""
        self._queue(self._apply_point)

    def hold(self, pointing: bool) -> None:
        """Keeps pointing (True) until told otherwise (False); switches to manual mode."""
        self._queue(lambda: self._apply_hold(bool(pointing)))

    def perform_action(self, kind: str) -> None:
        """An everyday action that is not pointing (one of ``ACTION_KINDS``)."""
        self._queue(lambda: self._apply_action(str(kind)))

    def add_passer_by(self) -> None:
        self._queue(self._apply_passer_by)

    def add_ghost(self) -> None:
        """A noise skeleton for a few seconds (the recognizer must reject it)."""
        self._queue(self._apply_ghost)

    def set_noise(self, level: float) -> None:
        """The sensor noise, scaled: 1 is a real sensor in clear view, 0 is perfect."""
        self._queue(lambda: self._apply_noise(float(level)))

    def set_config(self, config: PointbotConfig) -> None:
        """A new config (the virtual operator times its gestures by the hold time)."""
        self._queue(lambda: self._apply_config(config))

    def _queue(self, command: Callable[[], None]) -> None:
        with self._controls_lock:
            self._controls.append(command)

    # ---- generation (the pipeline thread) ------------------------------------------------------

    def _next(self) -> Frame:
        self._apply_controls()
        t = self._k / self.fps
        self._k += 1
        bodies: list[Body] = []
        bodies.extend(self._operator_frame(t).bodies)
        bodies.extend(self._passer_bodies(t))
        bodies.extend(self._ghost_bodies(t))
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
        frame = self._manual.read()
        assert frame is not None  # a non-realtime live source always has a next frame
        return frame

    def _passer_bodies(self, t: float) -> list[Body]:
        bodies = []
        alive = []
        for person, walk, t0 in self._passers:
            if t - t0 < walk.duration_s:
                bodies.append(person.body(walk, t - t0, t))
                alive.append((person, walk, t0))
        self._passers = alive
        return bodies

    def _ghost_bodies(self, t: float) -> list[Body]:
        """Sensor ghosts: a jumble of joints, re-drawn every frame (the paper's noise skeleton)."""
        self._ghosts = [g for g in self._ghosts if t < g[1]]
        bodies = []
        for body_id, _, center in self._ghosts:
            joints = center + self._rng.normal(0.0, 0.18, (25, 3))
            bodies.append(Body.from_arrays(body_id, joints))
        return bodies

    def _apply_controls(self) -> None:
        with self._controls_lock:
            controls = list(self._controls)
            self._controls.clear()
        for command in controls:
            command()

    def _apply_mode(self, mode: Mode) -> None:
        self.mode = "auto" if mode == "auto" and self.sim is not None else "manual"
        self._guide = None
        if self.mode == "auto" and self.holding:
            self._manual.stop_pointing()
            self.holding = False

    def _apply_heading(self, heading_deg: float) -> None:
        self.heading_deg = heading_deg % 360.0
        self._manual.set_heading(self.heading_deg)
        self._update_arm()

    def _apply_arm(self, arm: str) -> None:
        self.arm = "left" if arm == "left" else "right" if arm == "right" else "auto"
        self._update_arm()

    def _apply_speed_hand(self, height_m: float) -> None:
        self.speed_hand_m = height_m
        self._manual.set_speed_hand_height(height_m)

    def _apply_point(self) -> None:
        self._manual_mode()
        self._manual.trigger_gesture(hold_s=max(2.0, self.config.detection.hold_s + 1.0))
        self.gestures += 1

    def _apply_hold(self, pointing: bool) -> None:
        self._manual_mode()
        self.holding = pointing
        if pointing:
            self._manual.start_pointing()
            self.gestures += 1
        else:
            self._manual.stop_pointing()

    def _apply_action(self, kind: str) -> None:
        self._manual_mode()
        self.holding = False
        self._manual.perform_action(kind)

    def _apply_passer_by(self) -> None:
        if len(self._passers) < MAX_PASSERS:
            self._add_passer()

    def _apply_ghost(self) -> None:
        self._ghost_count += 1
        center = np.array([self._rng.uniform(-1.0, 1.0), 0.0, self._rng.uniform(1.2, 2.5)])
        t = self._k / self.fps
        self._ghosts.append((f"noise-{self._ghost_count}", t + GHOST_S, center))

    def _apply_config(self, config: PointbotConfig) -> None:
        self.config = config
        self._guide = None

    def _apply_noise(self, level: float) -> None:
        self.noise_level = max(0.0, level)
        self._sensor = self._make_sensor(self.noise_level)

    def _manual_mode(self) -> None:
        self.mode = "manual"
        self._guide = None

    def _update_arm(self) -> None:
        arm = self.arm if self.arm != "auto" else natural_arm(self.heading_deg)
        self._manual.set_arm(arm)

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
            "ghosts": len(self._ghosts),
            "manual_gestures": self.gestures,
            "holding": self.holding,
            "heading_deg": self.heading_deg,
            "arm": self.arm,
            "speed_hand_m": self.speed_hand_m,
        }


def demo_restart_hook(
    runtime: Runtime, source: DemoSource, after_s: float = 6.0
) -> Callable[[Snapshot], None]:
    """A frame hook that starts the demo run over a while after the robot reached the goal.

    Only in ``auto`` mode: whoever steers by hand decides for themselves when to reset.
    """
    reached_at: list[float | None] = [None]

    def hook(snapshot: Snapshot) -> None:
        robot = snapshot.robot
        if source.mode != "auto" or robot is None or not robot.goal_reached:
            reached_at[0] = None
            return
        if reached_at[0] is None:
            reached_at[0] = snapshot.t
        elif snapshot.t is not None and snapshot.t - reached_at[0] >= after_s:
            reached_at[0] = None
            if runtime.robot is not None:  # on the loop thread: reset it here, not queued
                for event in runtime.robot.reset():
                    runtime.bus.publish(event)

    return hook
