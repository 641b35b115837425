"""The pipeline loop: one thread moves frames from the source through the recognizer to the robot.

Views never touch the recognizer or the robot directly: the loop thread is their only user, so
neither needs a lock. What views see is an immutable :class:`Snapshot` the loop publishes after
every frame (latest wins: a slow view skips frames instead of slowing the pipeline down) and the
events on the :class:`EventBus`, a bounded history with increasing ids that the REST API pages
through and the WebSockets subscribe to.

Config changes may come from any thread (a REST PATCH, a GUI slider): :meth:`Runtime.patch_config`
validates them at once, so the caller gets its error, and the loop applies the new model to the
recognizer before its next frame. Every view is told through :meth:`Runtime.on_config`, which is
how a PATCH moves the slider in every open browser.
"""

from __future__ import annotations

import contextlib
import logging
import math
import threading
import time
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from app.config import PRESETS, PointbotConfig
from app.device.source import EndOfStream, FrameSource
from app.live.bus import EventBus, EventRecord
from app.live.protocols import FrameSink, RobotLink
from app.live.recording import RecordingManager, recording_failed_event
from app.live.stats import InputErrors, Stats
from app.pipeline.events import (
    ConfigChanged,
    RobotPaused,
    RobotResumed,
)
from app.pipeline.recognizer import Recognizer, RecognizerState
from app.pipeline.skeleton import Frame
from app.robot_sim.state import RobotState
from app.stall_watchdog import StallWatchdog

__all__ = [
    "EventBus",
    "EventRecord",
    "FrameSink",
    "InputErrors",
    "RobotLink",
    "Runtime",
    "Snapshot",
    "Stats",
    "flatten",
    "nest",
]

log = logging.getLogger("pointbot.runtime")


# --------------------------------------------------------------------------------------------
# Snapshots and statistics


@dataclass(frozen=True, slots=True)
class Snapshot:
    """Everything a view draws for one frame; immutable, handed over by reference."""

    version: int
    t: float | None
    frame: Frame | None
    recognizer: RecognizerState
    robot: RobotState | None
    config: PointbotConfig


# --------------------------------------------------------------------------------------------
# The runtime


ConfigListener = Callable[[PointbotConfig, str], None]
FrameHook = Callable[[Snapshot], None]


class Runtime:
    """Owns the loop thread; the single place where source, recognizer and robot meet."""

    def __init__(
        self,
        config: PointbotConfig,
        source: FrameSource,
        robot: RobotLink | None = None,
        *,
        source_name: str = "custom",
        bus: EventBus | None = None,
        recordings: RecordingManager | None = None,
        recordings_dir: str | Path = "recordings",
        sinks: Sequence[FrameSink] = (),
    ) -> None:
        """``recordings`` (default: one over ``recordings_dir``) and every one of ``sinks``
        get each processed frame; a sink that fails is stopped and counted, the loop goes on."""
        self.source = source
        self.source_name = source_name
        self.robot = robot
        self.bus = bus or EventBus()
        self.stats = Stats()
        self.input_errors = InputErrors()
        self._recognizer = Recognizer(config)
        self._config = config
        self._config_lock = threading.Lock()
        self._pending_config: PointbotConfig | None = None
        self._config_listeners: list[ConfigListener] = []
        self._frame_hooks: list[FrameHook] = []
        self._commands: deque[Callable[[], None]] = deque()
        self._snapshot_cond = threading.Condition()
        self._snapshot = Snapshot(0, None, None, self._recognizer.state(), None, config)
        if robot is not None:
            robot.set_config(config)
            self._snapshot = Snapshot(
                0, None, None, self._recognizer.state(), robot.state(), config
            )
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._last_t = -math.inf
        self.watchdog = StallWatchdog(lambda: self.config.source.stall_timeout_s)
        """The dead-man rule: a silent source ends the gesture and stops the robot."""
        self.recordings = recordings or RecordingManager(recordings_dir)
        self._sinks: tuple[FrameSink, ...] = (self.recordings, *sinks)

    # ---- lifecycle -------------------------------------------------------------------------

    def start(self) -> None:
        if self._thread is not None:
            return
        self.source.start()
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name="pointbot-pipeline", daemon=True)
        self._thread.start()

    def stop(self, timeout: float = 1.0) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout)
            self._thread = None
        try:
            self.source.stop()
        except Exception:
            log.exception("source stop failed")
        with self._snapshot_cond:
            self._snapshot_cond.notify_all()

    @property
    def running(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    # ---- config ----------------------------------------------------------------------------

    @property
    def config(self) -> PointbotConfig:
        with self._config_lock:
            return self._config

    def patch_config(self, patch: dict[str, Any], origin: str = "api") -> PointbotConfig:
        """Validates a nested partial patch and applies it; raises pydantic's ValidationError.

        ``{"preset": "paper"}`` applies the preset's values first. A patch that changes a value
        a preset governs, without naming a preset, makes the config ``custom``.
        """
        with self._config_lock:
            current = self._config
            patch = dict(patch)
            preset = patch.pop("preset", None)
            base = current
            if isinstance(preset, str) and preset in PRESETS:  # (a list is unhashable)
                base = current.with_preset(preset)  # type: ignore[arg-type]
            elif preset is not None:
                patch["preset"] = preset  # "custom" or invalid: let validation judge
            new = base.patched(patch)
            if preset is None and new.preset in PRESETS and _leaves_preset(new):
                new = new.patched({"preset": "custom"})
            if new == current:
                return current
            self._config = new
            self._pending_config = new
            listeners = tuple(self._config_listeners)
        self.bus.publish(ConfigChanged(t=self._snapshot.t, origin=origin, patch=patch))
        for listener in listeners:
            try:
                listener(new, origin)
            except Exception:
                log.exception("config listener failed")
        return new

    def set_config(self, config: PointbotConfig, origin: str = "api") -> PointbotConfig:
        """Replaces the whole config (``--config FILE``, a GUI preset)."""
        return self.patch_config(config.model_dump(), origin)

    def on_config(self, listener: ConfigListener) -> None:
        with self._config_lock:
            self._config_listeners.append(listener)

    # ---- commands into the loop thread ---------------------------------------------------------

    def call_in_loop(self, command: Callable[[], None]) -> None:
        """Runs ``command`` on the loop thread before the next frame (robot reset, pause)."""
        self._commands.append(command)

    def add_frame_hook(self, hook: FrameHook) -> None:
        """``hook(snapshot)`` runs on the loop thread after every frame (the virtual operator)."""
        self._frame_hooks.append(hook)

    def reset_robot(self) -> RobotState | None:
        """Resets the robot now, from any thread, and returns its new state."""
        if self.robot is None:
            return None
        done = threading.Event()

        def reset() -> None:
            assert self.robot is not None
            for event in self.robot.reset():
                self.bus.publish(event)
            self._publish_snapshot(self._snapshot.frame)
            done.set()

        if self.running:
            self.call_in_loop(reset)
            done.wait(2.0)
        else:
            reset()
        return self.robot.state()

    def set_robot_paused(self, paused: bool) -> None:
        if self.robot is None:
            return

        def apply() -> None:
            assert self.robot is not None
            if self.robot.paused != paused:
                self.robot.paused = paused
                kind = RobotPaused if paused else RobotResumed
                self.bus.publish(kind(t=self._snapshot.t))

        if self.running:
            self.call_in_loop(apply)
        else:
            apply()

    # ---- snapshots ---------------------------------------------------------------------------

    @property
    def snapshot(self) -> Snapshot:
        return self._snapshot

    def wait_snapshot(self, after_version: int, timeout: float) -> Snapshot:
        """The latest snapshot once it is newer than ``after_version`` (or on timeout)."""
        with self._snapshot_cond:
            if self._snapshot.version <= after_version and not self._stop.is_set():
                self._snapshot_cond.wait(timeout)
            return self._snapshot

    # ---- the loop ----------------------------------------------------------------------------

    def process_frame(self, frame: Frame) -> list[EventRecord]:
        """One pipeline step; the loop calls it, benchmarks and tests may call it directly."""
        self._apply_pending()
        if frame.t <= self._last_t:
            self._recognizer.reset()
            self.stats.restarts += 1
        self._last_t = frame.t
        self.watchdog.frame_seen()
        started = time.perf_counter()
        events = self._recognizer.process(frame)
        elapsed = time.perf_counter() - started
        self.stats.frame_arrived(elapsed)
        published = [self.bus.publish(e) for e in events]
        if self.robot is not None:
            try:
                notices = self.robot.handle(events, frame)
            except Exception as error:  # a simulator bug must not stop recognition
                self._loop_error(error)
                notices = []
            published += [self.bus.publish(e) for e in notices]
        for sink in self._sinks:
            try:
                sink.write(frame)
            except Exception as error:  # a full disk must not stop the pipeline
                self._sink_failed(sink, error, frame)
        snapshot = self._publish_snapshot(frame)
        for hook in self._frame_hooks:
            hook(snapshot)
        return published

    def _sink_failed(self, sink: FrameSink, error: Exception, frame: Frame) -> None:
        """Stops a failed sink and says so: counted, and ``recording_failed`` on the bus."""
        event = recording_failed_event(sink, error, frame.t)
        self.input_errors.count("recording", event.message)
        with contextlib.suppress(Exception):
            sink.stop()
        self.bus.publish(event)

    def source_stalled(self) -> list[EventRecord]:
        """The dead-man rule, on the loop thread: ends the operator's gesture
        (``pointing_ended``, reason ``source_stalled``), loses tracking, stops the robot."""
        events = self._recognizer.source_stalled("source_stalled")
        published = [self.bus.publish(e) for e in events]
        last = self._snapshot.frame
        if self.robot is not None:
            try:
                # The stop applies at once (a zero step): the robot must not wait for a frame.
                self.robot.handle(events, Frame(last.t if last is not None else 0.0))
            except Exception as error:
                self._loop_error(error)
        self._publish_snapshot(Frame(last.t) if last is not None else None)
        return published

    def _publish_snapshot(self, frame: Frame | None) -> Snapshot:
        snapshot = Snapshot(
            version=self._snapshot.version + 1,
            t=frame.t if frame is not None else None,
            frame=frame,
            recognizer=self._recognizer.state(),
            robot=self.robot.state() if self.robot is not None else None,
            config=self.config,
        )
        with self._snapshot_cond:
            self._snapshot = snapshot
            self._snapshot_cond.notify_all()
        return snapshot

    def _apply_pending(self) -> None:
        while self._commands:
            command = self._commands.popleft()
            try:
                command()
            except Exception as error:
                self._loop_error(error)
        with self._config_lock:
            pending, self._pending_config = self._pending_config, None
        if pending is not None:
            self._recognizer.config = pending
            if self.robot is not None:
                self.robot.set_config(pending)

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                self._apply_pending()
                try:
                    frame = self.source.read(self.watchdog.read_timeout())
                except EndOfStream:  # a finite source is done: keep serving what it showed
                    self.stats.finished = True
                    if self.watchdog.check():
                        self.source_stalled()
                    self._stop.wait(self.watchdog.read_timeout())
                    continue
                if frame is None:
                    self.stats.stalled()
                    if self.watchdog.check():
                        self.source_stalled()
                    continue
                self.process_frame(frame)
            except Exception as error:  # one bad frame must never end the loop
                self._loop_error(error)
                time.sleep(0.01)

    def _loop_error(self, error: BaseException) -> None:
        self.stats.loop_errors += 1
        self.stats.last_loop_error = f"{type(error).__name__}: {error}"
        log.exception("pipeline step failed")


def _leaves_preset(config: PointbotConfig) -> bool:
    """Whether ``config`` no longer holds the values of the preset it names."""
    values = config.model_dump()
    for section, fields in PRESETS[config.preset].items():
        for name, value in fields.items():
            if values[section][name] != value:
                return True
    return False


def flatten(values: dict[str, Any], prefix: str = "") -> Iterable[tuple[str, Any]]:
    """``{"a": {"b": 1}}`` -> ``("a.b", 1)``: the dotted paths the GUI bindings use."""
    for key, value in values.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict):
            yield from flatten(value, f"{path}.")
        else:
            yield path, value


def nest(path: str, value: Any) -> dict[str, Any]:
    """``nest("a.b", 1)`` -> ``{"a": {"b": 1}}``: a one-value config patch."""
    out: dict[str, Any] = value
    for key in reversed(path.split(".")):
        out = {key: out}
    return out
