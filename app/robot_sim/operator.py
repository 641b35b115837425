"""The virtual operator: a person watching the hallway map who steers the robot by pointing.

It behaves the way the paper's participants did: point toward the next corner a little before
the robot gets there (a person learns the system's latency, imperfectly: the timing is off by
a random amount), and when the robot has stopped (at the start, after a wall hit, or waiting at
a junction) react after a delay and point from where the robot is toward the next corner. Every
gesture carries an aim error whose size is drawn from the paper's measured spread (Table 1:
mean 3.59°, sd 2.18°) with a random sign, and the speed hand is held at a chosen height.

The gesture is not a shortcut: a synthetic human (:mod:`app.device.synthetic`) performs it
(raise, hold, lower) and its skeleton frames go through the real recognizer, whose events then
drive the robot. The operator only decides *when* and *where* to point; it sees the map and the
robot's pose and speed (as a person looking at the screen does), never the controller's mind.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from app.config import PointbotConfig
from app.device.synthetic import VirtualOperator, gesture_truth
from app.device.synthetic.body_model import Pose as BodyPose
from app.device.synthetic.body_model import forward_kinematics
from app.device.synthetic.motions import PointingMotion
from app.device.synthetic.operator import natural_arm
from app.pipeline.skeleton import Body, Frame
from app.robot_sim.geometry import sweep_disk, vector_heading
from app.robot_sim.simulation import Simulation

#: The synthetic gesture's raise time (s): the hand reaches the shoulder band about 0.6 s in.
RAISE_S = 0.9
LOWER_S = 0.8
#: How long the arm stays up after the gesture should have been recognised (s): a person lowers
#: the arm once the robot visibly reacts.
LINGER_S = 0.4


def draw_aim_error(rng: np.random.Generator, mean_deg: float, sd_deg: float) -> float:
    """A signed aim error: size from N(mean, sd) folded at zero, direction left or right."""
    size = abs(rng.normal(mean_deg, sd_deg)) if sd_deg > 0 else mean_deg
    return float(size if rng.random() < 0.5 else -size)


class IdleRenderer:
    """The operator standing idle, rendered in microseconds instead of a full body solve.

    Standing still, every joint is a fixed point plus the postural sway times a per-joint
    weight (the forward kinematics are affine in the torso shift), so both are computed once.
    The shortcut checks itself against the synthetic body's own rendering at construction
    and falls back to it if they differ (or if a sensor model makes frames stateful).
    """

    def __init__(self, body: VirtualOperator) -> None:
        self.body = body
        self._base: np.ndarray | None = None
        self._weights: np.ndarray | None = None
        person = body.person
        if body.sensor is not None:
            return
        try:
            zero = forward_kinematics(person.shape, person.placement, BodyPose())
            unit = forward_kinematics(
                person.shape, person.placement, BodyPose(torso_shift=np.array([1.0, 1.0, 1.0]))
            )
        except (TypeError, ValueError):  # the synthetic body's API changed: render normally
            return
        self._base, self._weights = zero, (unit - zero)[:, 0]
        for t in (0.0, 1.7, 13.3):
            if not np.allclose(self._joints(t), body.idle(1.0 / body.fps, t)[0].bodies[0].joints):
                self._base = self._weights = None
                return

    def _joints(self, t: float) -> np.ndarray:
        assert self._base is not None and self._weights is not None
        sway = self.body.person.sway
        if sway is None:
            return self._base.copy()
        return self._base + self._weights[:, None] * sway.shift(t)

    def frame(self, t: float) -> Frame:
        if self._base is None:
            return self.body.idle(1.0 / self.body.fps, t)[0]
        return Frame(float(t), (Body.from_arrays(self.body.person.body_id, self._joints(t)),))


class HallwayOperator:
    """Decides the gestures for one trial and renders them, frame by frame, with a synthetic body.

    Call :meth:`frame` once per frame time (``k / fps``), feed the frame to the recognizer and
    its events to the simulation, and step the simulation by ``1 / fps``.
    """

    def __init__(
        self,
        sim: Simulation,
        config: PointbotConfig,
        rng: np.random.Generator,
        linger_s: float = LINGER_S,
    ) -> None:
        """``linger_s``: how long the arm stays up after recognition (the live demo holds it
        longer, so that a watcher sees each gesture; the experiments use the default)."""
        self.sim = sim
        self.config = config
        self.robot = config.robot
        self.rng = rng
        self.fps = self.robot.virtual_frame_rate_hz
        self.body = VirtualOperator(fps=self.fps, tolerance_m=config.detection.tolerance_m)
        self._queue: deque[Frame] = deque()
        self._idle = IdleRenderer(self.body)
        self._react_at: float | None = None
        self._signalled = 0
        """Index of the last path vertex whose turn has been pointed at."""
        self._lead_s: float | None = None
        self._last_recovery: np.ndarray | None = None
        self._lookahead = self.robot.virtual_lookahead
        self.latency_s = self._gesture_latency()
        self.hold_s = max(0.1, self.latency_s - RAISE_S + linger_s)
        self.gestures: list[dict[str, float | str]] = []

    def _gesture_latency(self) -> float:
        """Seconds from starting a gesture to its recognition: what a practised person expects."""
        motion = PointingMotion(heading_deg=0.0, raise_s=RAISE_S, hold_s=2.0, lower_s=LOWER_S)
        truth = gesture_truth(
            motion, self.body.person, 0.0, self.fps, self.config.detection.tolerance_m
        )
        return truth.expected_detection_t(self.config.detection.hold_s, self.fps)

    @property
    def busy(self) -> bool:
        """Whether a gesture is under way (frames still queued)."""
        return bool(self._queue)

    def frame(self, t: float) -> Frame:
        """The skeleton frame at time ``t``: a gesture's next frame, or the person standing idle."""
        if not self._queue:
            self._decide(t)
        if self._queue:
            return self._queue.popleft()
        return self._idle.frame(t)

    # -- decisions -------------------------------------------------------------------------

    def _decide(self, t: float) -> None:
        sim = self.sim
        if sim.done:
            return
        hallway = sim.map
        position = sim.pose.position
        segment, remaining = hallway.progress(position)
        last_vertex = len(hallway.path) - 1
        if self._needs_gesture():
            if self._react_at is None:
                mean = self.robot.virtual_reaction_s
                delay = self.rng.normal(mean, 0.25 * mean)
                self._react_at = t + max(0.1, delay)
            if t + 1e-9 < self._react_at:
                return
            self._react_at = None
            if remaining < hallway.corridor_width / 2.0:
                self._signalled = max(self._signalled, segment + 1)
            moved = self._last_recovery is not None and (
                np.linalg.norm(position - self._last_recovery) > hallway.corridor_width / 4.0
            )
            self._lookahead = (
                self.robot.virtual_lookahead
                if moved or self._last_recovery is None
                else 0.6 * self._lookahead
            )
            self._last_recovery = position.copy()
            ahead = max(self._lookahead, 1.0)
            if remaining > hallway.corridor_width / 2.0:
                ahead = min(ahead, remaining)  # not past this corridor's corner yet
            target = self._visible_target(position, ahead)
            heading = vector_heading(target - position)
            why = "start" if not self.gestures else "junction" if sim.waiting else "recover"
            self._point(t, heading, why)
            return
        self._react_at = None
        corner = segment + 1
        if corner >= last_vertex or corner <= self._signalled or sim.pose.speed <= 0.0:
            return
        if self._lead_s is None:
            self._lead_s = self.latency_s + self.rng.normal(0.0, self.robot.virtual_timing_sd_s)
        if remaining <= sim.pose.speed * self._lead_s:
            self._lead_s = None
            self._signalled = corner
            heading = vector_heading(hallway.path[corner + 1] - hallway.path[corner])
            self._point(t, heading, "corner")

    def _visible_target(self, position: np.ndarray, ahead: float) -> np.ndarray:
        """The furthest centre-line point up to ``ahead`` that the robot could drive straight to.

        A person does not point a robot that is stuck at a corner's inner edge through that
        edge; they point at the part of the corridor it can actually reach.
        """
        hallway, radius = self.sim.map, self.robot.radius
        target = hallway.point_ahead(position, ahead)
        for distance in np.linspace(ahead, 0.5, 12):
            target = hallway.point_ahead(position, float(distance))
            motion = target - position
            if sweep_disk(position, motion, radius, hallway.walls) is None:
                return target
        return target

    def _needs_gesture(self) -> bool:
        """The robot stands and will not move on its own (what its status light would show)."""
        return self.sim.awaiting_command

    def _point(self, t: float, heading_deg: float, why: str) -> None:
        error = draw_aim_error(
            self.rng, self.robot.virtual_error_mean_deg, self.robot.virtual_error_sd_deg
        )
        aimed = heading_deg + error
        motion = PointingMotion(
            heading_deg=aimed,
            arm=natural_arm(aimed, self.body.person.placement.facing_deg),
            speed_hand_height_m=self.robot.virtual_speed_hand_m,
            raise_s=RAISE_S,
            hold_s=self.hold_s,
            lower_s=LOWER_S,
        )
        # render() rather than point(): the experiment needs the frames, not the ground truth,
        # whose root finding costs as much again as the rendering.
        self._queue.extend(self.body.render(motion, t))
        self.gestures.append({"t": t, "heading_deg": heading_deg, "error_deg": error, "why": why})
