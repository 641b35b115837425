"""The source line of the GUI's status: name, rate, and what the source reports about itself.

A camera source reports its resolution, frame rate and latencies under ``detail["camera"]``;
they are shown as one line (``640×480 @ 30 fps · capture→frame 31 ms · capture→event 33 ms``)
so the operator sees at a glance whether the camera keeps up. Other sources show their first
few details as they are.
"""

from __future__ import annotations

from typing import Any

from app.device.source import SourceStatus
from app.scene.markdown_text import md_text


def source_summary(name: str, status: SourceStatus) -> str:
    """Markdown for the source line of the GUI's status."""
    detail = dict(status.detail)
    text = f"**{name}** · {status.frame_rate_hz:.0f} Hz"
    camera = detail.pop("camera", None)
    if isinstance(camera, dict):
        text += f"  \n{camera_summary(camera, status.frames_dropped)}"
    if detail:
        shown = ", ".join(
            f"{k} {v:.2f}" if isinstance(v, float) else f"{k} {md_text(v)}"
            for k, v in list(detail.items())[:4]
        )
        text += f"  \n{shown}"
    if camera is not None and status.last_error and not status.connected:
        text += f"  \n⚠ {md_text(status.last_error)}"
    return text


def camera_summary(camera: dict[str, Any], dropped: int = 0) -> str:
    """``640×480 @ 30 fps · capture→frame 31 ms · capture→event 33 ms · 2 dropped``."""
    resolution = camera.get("resolution")
    parts = [
        f"{resolution[0]}×{resolution[1]} @ {camera.get('fps') or 0:.0f} fps"
        if resolution
        else "camera not open"
    ]
    for key, label in (
        ("capture_to_frame_ms", "capture→frame"),
        ("capture_to_event_ms", "capture→event"),
    ):
        p50 = (camera.get(key) or {}).get("p50")
        if p50 is not None:
            parts.append(f"{label} {p50:.0f} ms")
    if dropped:
        parts.append(f"{dropped} dropped")
    return " · ".join(parts)
