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
import time
from typing import Any

import viser

from app.device.interactive import ArmChoice, InteractiveSource
from app.device.synthetic import ACTION_KINDS
from app.live.runtime import Runtime, Snapshot
from app.scene.bindings import ConfigBindings, checkbox, dropdown, slider
from app.scene.markdown_text import event_line, md_text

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
        with gui.add_folder("Detection"):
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
            checkbox(gui, b, "body.check_plausibility", "Reject noise skeletons")
            slider(gui, b, "operator.lost_timeout_s", "Operator timeout (s)", 0.5, 0.0, 10.0)
        with gui.add_folder("Filter", expand_by_default=False):
            checkbox(gui, b, "filter.enabled", "One Euro filter")
            slider(gui, b, "filter.min_cutoff_hz", "Min cutoff (Hz)", 0.1, 0.1, 10.0)
            slider(gui, b, "filter.beta", "Beta", 0.1, 0.0, 20.0)
            slider(gui, b, "filter.d_cutoff_hz", "Speed cutoff (Hz)", 0.1, 0.1, 10.0)
        with gui.add_folder("Speed"):
            slider(gui, b, "speed.v_min", "V min (px/s)", 0.1, 0.0, 20.0)
            slider(gui, b, "speed.v_max", "V max (px/s)", 0.1, 0.0, 20.0)
            slider(gui, b, "speed.h_min_m", "H at V min (m)", 0.05, -1.5, 1.5)
            slider(gui, b, "speed.h_max_m", "H at V max (m)", 0.05, -1.5, 1.5)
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
        with gui.add_folder("Sensor", expand_by_default=False):
            slider(gui, b, "sensor.yaw_deg", "Yaw (°)", 5.0, -180.0, 180.0)
        self._build_source_folder(gui)
        with gui.add_folder("Recording", expand_by_default=False):
            self.record = gui.add_button("Start recording", icon=viser.Icon.PLAYER_RECORD)
            self.record_status = gui.add_markdown("not recording")
            self.record.on_click(lambda _: self._toggle_recording())
        with gui.add_folder("Events"):
            self.log = gui.add_markdown("no events yet")
        self._log_id = -1
        self._last_status = 0.0
        self._status_text = ""
        self._robot_text = ""

    # ---- source controls -----------------------------------------------------------------------

    def _build_source_folder(self, gui: viser.GuiApi) -> None:
        source = self.runtime.source
        with gui.add_folder("Source"):
            self.source_info = gui.add_markdown(f"**{self.runtime.source_name}**")
            if not isinstance(source, InteractiveSource):
                return
            mode = gui.add_dropdown(
                "Operator",
                ("auto", "manual") if source.guided else ("manual",),
                initial_value=source.mode,
                hint="auto: the virtual operator guides the robot; manual: you point.",
            )
            heading = gui.add_slider(
                "Heading (°)", min=0, max=355, step=5, initial_value=0,
                hint="Map heading the synthetic person points at (0 = north, clockwise).",
            )  # fmt: skip
            arm = gui.add_dropdown("Arm", ("auto", "left", "right"), initial_value="auto")
            speed_hand = gui.add_slider(
                "Speed hand H (m)", min=-0.6, max=0.6, step=0.05, initial_value=0.0,
                hint="The other hand's height minus the head's (equation 2).",
            )  # fmt: skip
            point = gui.add_button("Point", icon=viser.Icon.HAND_FINGER)
            hold = gui.add_checkbox(
                "Keep pointing", False,
                hint="Hold the arm up; move the heading and speed-hand sliders to steer live.",
            )  # fmt: skip
            action = gui.add_dropdown(
                "Not pointing", ACTION_KINDS, initial_value=ACTION_KINDS[0],
                hint="Everyday actions that bring a hand to shoulder height: the robust preset "
                "must not take them for pointing.",
            )  # fmt: skip
            do_action = gui.add_button("Do action", icon=viser.Icon.PLAYER_PLAY)
            passer = gui.add_button("Add passer-by", icon=viser.Icon.WALK)
            ghost = gui.add_button(
                "Add noise skeleton", icon=viser.Icon.GHOST,
                hint="A sensor ghost for 3 s: the plausibility checks must reject it.",
            )  # fmt: skip
            noise = gui.add_slider(
                "Sensor noise", min=0.0, max=3.0, step=0.1,
                initial_value=float(source.noise_level),
                hint="Kinect v2 jitter, scaled: 1 is a real sensor in clear view, 0 is perfect.",
            )  # fmt: skip
            mode.on_update(lambda _: source.set_mode("auto" if mode.value == "auto" else "manual"))
            heading.on_update(lambda _: source.set_heading(heading.value))
            arm.on_update(lambda _: source.set_arm(_arm_choice(arm.value)))
            speed_hand.on_update(lambda _: source.set_speed_hand(speed_hand.value))
            noise.on_update(lambda _: source.set_noise(noise.value))

            def do_point(_: Any) -> None:
                source.point()
                mode.value = "manual"

            point.on_click(do_point)

            def do_hold(_: Any) -> None:
                source.hold(hold.value)
                if hold.value:
                    mode.value = "manual"

            hold.on_update(do_hold)

            def do_everyday(_: Any) -> None:
                source.perform_action(action.value)
                hold.value = False
                mode.value = "manual"

            do_action.on_click(do_everyday)
            passer.on_click(lambda _: source.add_passer_by())
            ghost.on_click(lambda _: source.add_ghost())
            self.source_mode = mode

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

    def update(self, snapshot: Snapshot, scene_stats: dict[str, Any]) -> None:
        """Refreshes the text panels, at most 5 times a second (markdown is not free)."""
        now = time.monotonic()
        if now - self._last_status < 0.2:
            return
        self._last_status = now
        rt = self.runtime
        rec = snapshot.recognizer
        gesture = rec.gesture
        operator = md_text(rec.operator_id) if rec.operator_id else "none"
        if gesture is not None:
            state = (
                f"pointing {gesture.arm} · **{gesture.compass}** "
                f"{gesture.heading_deg:.0f}° · speed {gesture.speed:.2f} px/s"
            )
        else:
            op = next((b for b in rec.bodies if b.is_operator), None)
            holding = next((b for b in rec.bodies if b.phase == "holding"), None)
            if holding is not None:
                state = f"{md_text(holding.id)} holding {holding.hold_progress:.0%}"
            else:
                state = op.phase if op is not None else "idle"
        people = len([b for b in rec.bodies if not b.stale])
        noise = len([b for b in rec.bodies if b.rejected is not None and not b.stale])
        text = (
            f"**Operator** {operator} · **bodies** {people} ({noise} rejected)  \n"
            f"**State** {state}  \n"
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
        info = f"**{rt.source_name}** · {source_status.frame_rate_hz:.0f} Hz"
        if detail:
            shown = ", ".join(
                f"{k} {v:.2f}" if isinstance(v, float) else f"{k} {md_text(v)}"
                for k, v in list(detail.items())[:4]
            )
            info += f"  \n{shown}"
        if info != self.source_info.content:
            self.source_info.content = info


def _arm_choice(value: str) -> ArmChoice:
    return "left" if value == "left" else "right" if value == "right" else "auto"
