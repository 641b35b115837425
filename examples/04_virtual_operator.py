"""Render a synthetic operator's pointing gestures and run them through the recognizer.

    python examples/04_virtual_operator.py

Shows the API the simulator and the evaluation use: each gesture comes with its ground truth
(the intended heading, when the hand entered the shoulder band), so the recognizer's heading
error and detection delay can be read off directly.
"""

from __future__ import annotations

from app.config import preset_config
from app.device.synthetic import SensorNoise, VirtualOperator
from app.pipeline import PointingStarted, Recognizer


def main() -> None:
    operator = VirtualOperator(noise=SensorNoise(), seed=1)
    recognizer = Recognizer(preset_config("robust"))
    t = 0.0
    for heading in (0.0, 45.0, -60.0, 100.0):
        frames = operator.idle(1.0, t0=t)
        gesture = operator.point(heading, t0=operator.next_t(t, 1.0), speed_hand_height_m=0.0)
        t = gesture.t_next
        for frame in frames + gesture.frames:
            for event in recognizer.process(frame):
                if isinstance(event, PointingStarted):
                    truth = gesture.truth
                    error = (event.heading_deg - truth.heading_deg + 180) % 360 - 180
                    delay = event.t - truth.t_band_enter
                    print(f"pointed {truth.heading_deg:6.1f}°  recognised "
                          f"{event.heading_deg:6.1f}° (error {error:+.2f}°), "
                          f"{delay:.2f} s after the hand reached shoulder height")  # fmt: skip


if __name__ == "__main__":
    main()
