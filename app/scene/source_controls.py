"""The GUI's Source folder: what a demo operator uses to steer the synthetic person.

Auto (the virtual operator guides the robot) or manual: point once or keep pointing while the
heading, arm and speed-hand sliders steer live, perform an everyday action that is not pointing,
add passers-by and noise skeletons, and turn the sensor noise up or down. Shown for a source that
is an :class:`~app.device.interactive.InteractiveSource`; any other gets its name and status only.
"""

from __future__ import annotations

from typing import Any

import viser

from app.device.interactive import ArmChoice, InteractiveSource
from app.device.synthetic import ACTION_KINDS
from app.live.runtime import Runtime


def build_source_folder(gui: viser.GuiApi, runtime: Runtime) -> tuple[Any, Any, Any]:
    """Builds the folder; returns its info markdown, the mode dropdown and the keep-pointing
    checkbox (both None for a source without controls), which the panel keeps in step with
    what the source does."""
    source = runtime.source
    with gui.add_folder("Source"):
        info = gui.add_markdown(f"**{runtime.source_name}**")
        if not isinstance(source, InteractiveSource):
            return info, None, None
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

        def change_mode(event: viser.GuiEvent) -> None:
            # Only a browser's change is a control; the panel's own write-back (no client: the
            # source changed mode by itself or through the API) must not restart the operator.
            if event.client is not None:
                source.set_mode("auto" if mode.value == "auto" else "manual")

        mode.on_update(change_mode)
        heading.on_update(lambda _: source.set_heading(heading.value))
        arm.on_update(lambda _: source.set_arm(_arm_choice(arm.value)))
        speed_hand.on_update(lambda _: source.set_speed_hand(speed_hand.value))
        noise.on_update(lambda _: source.set_noise(noise.value))

        def do_point(_: Any) -> None:
            source.point()
            mode.value = "manual"

        point.on_click(do_point)

        def do_hold(event: viser.GuiEvent) -> None:
            if event.client is None:
                return  # the panel showing what the source does, not a control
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
        return info, mode, hold


def _arm_choice(value: str) -> ArmChoice:
    return "left" if value == "left" else "right" if value == "right" else "auto"
