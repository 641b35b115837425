"""The viser GUI: folders bound to the one config model, robot and source controls, status, log.

Binding works both ways through the runtime, never around it: a control's change becomes a
config patch (validated like a REST PATCH; a refused value springs back and the browser gets a
notification saying why), and every config change, from wherever it came, is written back to
every bound control, which viser broadcasts to every open browser. Server-side assignments also
fire viser's update callbacks (with no client), which the binding ignores, so nothing loops.

Slider ranges and hover hints come from the config model's ``Field`` bounds and descriptions, so
a slider cannot offer a value the model would refuse.
"""

from __future__ import annotations

import logging
import math
import time
from typing import Any

import viser

from app.live.runtime import Runtime, Snapshot
from app.scene.bindings import ConfigBindings, checkbox, dropdown, slider
from app.scene.camera import PRESETS
from app.scene.describe import body_state, featured_body, in_view
from app.scene.gui_pointing import add_criterion_controls, add_sensor_controls
from app.scene.markdown_text import event_line, md_text
from app.scene.source_controls import build_source_folder
from app.scene.source_info import source_summary

log = logging.getLogger("pointbot.scene")


class PointbotGui:
    """Builds the panel once; :meth:`update` refreshes the status and the event log."""

    def __init__(self, server: viser.ViserServer, runtime: Runtime) -> None:
        self.server = server
        self.runtime = runtime
        gui = server.gui
        self.bindings = ConfigBindings(runtime)
        b = self.bindings

        with gui.add_folder("Status"):
            self.status = gui.add_markdown("starting…")
        # What a demo operator uses first; the tuning below starts collapsed.
        self.source_info, self.source_mode, self.source_hold = build_source_folder(gui, runtime)
        self._build_camera_folder(gui)
        with gui.add_folder("Robot"):
            dropdown(gui, b, "robot.controller", "Controller", ("feedback", "open-loop"))
            checkbox(gui, b, "robot.follow_updates", "Follow updates")
            self.robot_status = gui.add_markdown("")
            self.pause = gui.add_button("Pause", icon=viser.Icon.PLAYER_PAUSE)
            self.resume = gui.add_button("Start", icon=viser.Icon.PLAYER_PLAY, visible=False)
            self.reset = gui.add_button("Reset", icon=viser.Icon.REFRESH)
            self.pause.on_click(lambda _: self._set_paused(True))
            self.resume.on_click(lambda _: self._set_paused(False))
            self.reset.on_click(lambda _: self._reset_robot())
        with gui.add_folder("Events"):
            self.log = gui.add_markdown("no events yet")
        with gui.add_folder("Detection", expand_by_default=False):
            dropdown(gui, b, "preset", "Preset", ("robust", "paper", "custom"))
            self.tolerance = slider(gui, b, "detection.tolerance_m", "Tolerance (m)", 0.01, 0.01)
            self.hold = slider(gui, b, "detection.hold_s", "Hold time (s)", 0.05, 0.0, 5.0)
            dropdown(
                gui,
                b,
                "detection.ray_method",
                "Ray",
                ("shoulder-hand", "head-hand", "elbow-hand"),
            )
            slider(gui, b, "detection.release_hysteresis_m", "Release margin (m)", 0.01)
            checkbox(gui, b, "detection.require_extension", "Arm stretched")
            slider(gui, b, "detection.min_extension", "Min extension", 0.01)
            checkbox(gui, b, "detection.check_spread", "Steady direction")
            slider(gui, b, "detection.max_spread_deg", "Max spread (°)", 0.5, 0.5, 45.0)
            checkbox(gui, b, "detection.reject_symmetric", "Reject both arms")
            checkbox(gui, b, "detection.reject_contact", "Reject touching")
            checkbox(gui, b, "detection.require_tracked_arm", "Tracked arm only")
            slider(gui, b, "detection.min_tracked_share", "Tracked share", 0.05)
            add_criterion_controls(gui, b)
            checkbox(gui, b, "body.check_plausibility", "Reject noise skeletons")
            slider(gui, b, "operator.lost_timeout_s", "Operator timeout (s)", 0.5, 0.0, 10.0)
        with gui.add_folder("Filter", expand_by_default=False):
            checkbox(gui, b, "filter.enabled", "One Euro filter")
            slider(gui, b, "filter.min_cutoff_hz", "Min cutoff (Hz)", 0.1, 0.1, 10.0)
            slider(gui, b, "filter.beta", "Beta", 0.1, 0.0, 20.0)
            slider(gui, b, "filter.d_cutoff_hz", "Speed cutoff (Hz)", 0.1, 0.1, 10.0)
        with gui.add_folder("Speed", expand_by_default=False):
            slider(gui, b, "speed.v_min", "V min (px/s)", 0.1, 0.0, 20.0)
            slider(gui, b, "speed.v_max", "V max (px/s)", 0.1, 0.0, 20.0)
            slider(gui, b, "speed.h_min_m", "H at V min (m)", 0.05, -1.5, 1.5)
            slider(gui, b, "speed.h_max_m", "H at V max (m)", 0.05, -1.5, 1.5)
        add_sensor_controls(gui, b)
        with gui.add_folder("Recording", expand_by_default=False):
            self.record = gui.add_button("Start recording", icon=viser.Icon.PLAYER_RECORD)
            self.record_status = gui.add_markdown("not recording")
            self.record.on_click(lambda _: self._toggle_recording())
        self._log_id = -1
        self._last_status = 0.0
        self._status_text = ""
        self._robot_text = ""

    # ---- camera presets ------------------------------------------------------------------------

    def _build_camera_folder(self, gui: viser.GuiApi) -> None:
        with gui.add_folder("Camera"):
            views = gui.add_button_group("View", tuple(PRESETS))
            views.on_click(lambda event: self._look(event.client, str(views.value)))

    @staticmethod
    def _look(client: viser.ClientHandle | None, preset: str) -> None:
        """Moves the camera of the browser that asked (other browsers keep theirs)."""
        pose = PRESETS.get(preset)
        if client is None or pose is None:
            return
        with client.atomic():
            client.camera.fov = math.radians(pose.fov_deg)
            client.camera.position = pose.position
            client.camera.look_at = pose.look_at

    # ---- actions ---------------------------------------------------------------------------

    def _reset_robot(self) -> None:
        self.runtime.reset_robot()

    def _set_paused(self, paused: bool) -> None:
        self.runtime.set_robot_paused(paused)
        self.pause.visible = not paused
        self.resume.visible = paused

    def _toggle_recording(self) -> None:
        recordings = self.runtime.recordings
        if recordings.status()["recording"]:
            recordings.stop()
            self.record.label = "Start recording"
        else:
            recordings.start()
            self.record.label = "Stop recording"

    # ---- per-frame refresh ---------------------------------------------------------------------

    def update(
        self, snapshot: Snapshot, scene_stats: dict[str, Any], noise_ids: set[str] | None = None
    ) -> None:
        """Refreshes the text panels, at most 5 times a second (markdown is not free)."""
        now = time.monotonic()
        if now - self._last_status < 0.2:
            return
        self._last_status = now
        rt = self.runtime
        rec = snapshot.recognizer
        operator = md_text(rec.operator_id) if rec.operator_id else "none"
        state = md_text(body_state(featured_body(rec)))
        if rec.gesture is not None:
            state += f" · speed {rec.gesture.speed:.2f} px/s"
        counts = in_view(rec, noise_ids)
        text = (
            f"**State** {state}  \n"
            f"**In view** {counts} (operator id: {operator})  \n"
            f"**Frame rate** {rt.stats.frame_rate_hz:.1f} Hz · **recognizer** "
            f"{rt.stats.recognizer_ms:.2f} ms · **scene** "
            f"{scene_stats.get('render_ms', 0):.1f} ms  \n"
            f"t = {snapshot.t if snapshot.t is not None else 0:.1f} s · frames {rt.stats.frames}"
            f" · input errors {rt.input_errors.as_dict()['total']}"
        )
        if text != self._status_text:
            self.status.content = text
            self._status_text = text

        robot = snapshot.robot
        if robot is not None:
            m = robot.metrics
            pose = robot.robot
            cmd = robot.command
            command = f"{cmd.heading_deg:.0f}° at {cmd.speed:.2f} px/s" if cmd else "none"
            mode = robot.controller_state.mode
            done = "**goal reached** · " if robot.goal_reached else ""
            paused = "**paused** · " if robot.paused else ""
            rtext = (
                f"{done}{paused}{robot.controller} ({mode})  \n"
                f"pose ({pose.x:.1f}, {pose.y:.1f}) px, {pose.heading_deg:.0f}°, "
                f"{pose.speed:.2f} px/s  \ncommand {command}  \n"
                f"time {m.elapsed_s:.1f} s · gestures {m.gestures} · wall hits "
                f"{m.wall_hits} · path {m.path_length:.0f} px · avg {m.avg_speed:.2f} px/s"
            )
            if rtext != self._robot_text:
                self.robot_status.content = rtext
                self._robot_text = rtext

        if rt.bus.last_id != self._log_id:
            self._log_id = rt.bus.last_id
            lines = [event_line(e) for e in reversed(rt.bus.latest(10))]
            self.log.content = "  \n".join(lines) if lines else "no events yet"

        status = rt.recordings.status()
        rec_text = (
            f"recording {md_text(status['path'])} · {status['frames']} frames"
            if status["recording"]
            else "not recording"
        )
        if rec_text != self.record_status.content:
            self.record_status.content = rec_text
        source_status = rt.source.status()
        detail = source_status.detail
        mode = detail.get("mode")
        if self.source_mode is not None and mode not in (None, self.source_mode.value):
            self.source_mode.value = mode  # the dropdown shows what the source does
        holding = detail.get("holding")
        hold = self.source_hold
        if hold is not None and isinstance(holding, bool) and hold.value != holding:
            hold.value = holding
        if "mode" in detail:  # the demo: what it does, and who is in view (as drawn)
            info = f"**{rt.source_name}** · {source_status.frame_rate_hz:.0f} Hz"
            info += f" · operator {detail['mode']} · sensor noise {detail.get('noise', 0):.1f}"
            info += f"  \nin view: passers-by {counts.people} · noise skeletons {counts.rejected}"
        else:  # a camera: resolution, rate and latency; other sources their first details
            info = source_summary(rt.source_name, source_status)
        if info != self.source_info.content:
            self.source_info.content = info
