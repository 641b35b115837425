"""GUI controls of the real-people criterion and the sensor's tilt (the Detection and Sensor
folders of :class:`app.scene.gui.PointbotGui`), kept apart so the panel's module stays small."""

from __future__ import annotations

import viser

from app.scene.bindings import ConfigBindings, checkbox, dropdown, slider


def add_criterion_controls(gui: viser.GuiApi, bindings: ConfigBindings) -> None:
    """The elevation band, floor pointing and the rise cue, inside the Detection folder."""
    dropdown(gui, bindings, "detection.criterion", "Criterion", ("elevation", "height"))
    slider(gui, bindings, "detection.min_elevation_deg", "Lowest arm (°)", 1.0, -60.0, 30.0)
    slider(gui, bindings, "detection.max_elevation_deg", "Highest arm (°)", 1.0, 0.0, 90.0)
    checkbox(gui, bindings, "detection.floor_pointing", "Floor pointing")
    checkbox(gui, bindings, "detection.require_rise", "Arm rises into pose")
    slider(gui, bindings, "detection.rise_min_extension", "Rise straightness", 0.01, 0.5, 1.0)


def add_sensor_controls(gui: viser.GuiApi, bindings: ConfigBindings) -> None:
    """The Sensor folder: yaw on the map, and how skeletons are levelled."""
    with gui.add_folder("Sensor", expand_by_default=False):
        slider(gui, bindings, "sensor.yaw_deg", "Yaw (°)", 5.0, -180.0, 180.0)
        dropdown(gui, bindings, "sensor.level", "Leveling", ("auto", "config", "off"))
        slider(gui, bindings, "sensor.pitch_deg", "Pitch down (°)", 0.5, -45.0, 45.0)
        slider(gui, bindings, "sensor.roll_deg", "Roll (°)", 0.5, -45.0, 45.0)
