"""When the scene draws: only with a browser watching, at most at the display rate.

Drawing a frame of six people costs the server a few milliseconds of CPU, most of it building
and serialising viser messages that only a connected browser would read. So the render thread
asks this schedule three things: is anyone watching (wait until someone is), must the current
state be drawn now even if unchanged (a browser just connected and needs it), and how long to
wait after a draw so that draws stay at or under the display rate however fast frames come.
"""

from __future__ import annotations

import threading
import time

#: Browsers refresh at about 60 Hz, the sensors deliver 30 Hz; drawing faster than the source
#: would only redraw the same frame, and 30 Hz keeps a 300 Hz ingest from costing 10x.
DISPLAY_RATE_HZ = 30.0


class DrawSchedule:
    """Viewer count, redraw requests and pacing, shared by viser's callbacks and the render loop."""

    def __init__(self, max_rate_hz: float = DISPLAY_RATE_HZ) -> None:
        if not max_rate_hz > 0:
            raise ValueError(f"max_rate_hz must be positive, got {max_rate_hz!r}")
        self.period_s = 1.0 / max_rate_hz
        self._lock = threading.Lock()
        self._viewers: set[int] = set()
        self._watched = threading.Event()
        self._redraw = False
        self.undrawn_no_client = 0
        """Frames that arrived while nobody was watching (not drawn, by design)."""

    @property
    def viewers(self) -> int:
        return len(self._viewers)

    def client_connected(self, client_id: int) -> None:
        with self._lock:
            self._viewers.add(client_id)
            self._redraw = True
            self._watched.set()

    def client_disconnected(self, client_id: int) -> None:
        with self._lock:
            self._viewers.discard(client_id)
            if not self._viewers:
                self._watched.clear()

    def wake(self) -> None:
        """Ends any wait for a viewer (the view is stopping)."""
        self._watched.set()

    def wait_for_viewer(self, timeout_s: float) -> bool:
        """True once at least one browser is connected; False after ``timeout_s`` without one."""
        return self._watched.wait(timeout_s) and bool(self._viewers)

    def take_redraw(self) -> bool:
        """True once after each connect: the current state must be drawn even if unchanged."""
        with self._lock:
            redraw, self._redraw = self._redraw, False
            return redraw

    def count_undrawn(self, frames: int) -> None:
        if frames > 0:
            self.undrawn_no_client += frames

    def pace(self, stop: threading.Event, drawn_at: float) -> None:
        """Waits until one period after ``drawn_at`` (``time.monotonic()`` before the draw)."""
        delay = drawn_at + self.period_s - time.monotonic()
        if delay > 0:
            stop.wait(delay)
