"""What the GUI's source controls need of a synthetic scene it can steer.

The demo source (:class:`~app.live.demo.DemoSource`) implements it; the GUI shows its controls
only for a source that does (``isinstance(source, InteractiveSource)``).
"""

from __future__ import annotations

from typing import Literal, Protocol, runtime_checkable

from app.config import PointbotConfig
from app.device.source import FrameSource

OperatorMode = Literal["auto", "manual"]
ArmChoice = Literal["auto", "left", "right"]


@runtime_checkable
class InteractiveSource(FrameSource, Protocol):
    """A synthetic person the GUI steers by hand, perhaps guided by a virtual operator."""

    mode: OperatorMode
    noise_level: float

    @property
    def guided(self) -> bool:
        """A virtual operator can take over (``auto`` mode exists)."""
        ...

    def set_mode(self, mode: OperatorMode) -> None: ...

    def set_heading(self, heading_deg: float) -> None: ...

    def set_arm(self, arm: ArmChoice) -> None: ...

    def set_speed_hand(self, height_m: float) -> None: ...

    def point(self) -> None: ...

    def hold(self, pointing: bool) -> None: ...

    def perform_action(self, kind: str) -> None: ...

    def add_passer_by(self) -> None: ...

    def add_ghost(self) -> None: ...

    def set_noise(self, level: float) -> None: ...

    def set_config(self, config: PointbotConfig) -> None: ...
