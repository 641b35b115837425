"""The viser view: builds the scene and the GUI once, then redraws the latest snapshot.

A render thread draws the runtime's latest snapshot inside ``server.atomic()``, so browsers
apply a frame's updates together. When it draws is up to :class:`~app.scene.schedule.DrawSchedule`:
only while a browser is connected (nobody watching costs nothing but viser's idle loop), at most
at the display rate (30 Hz, however fast the source) and only snapshots that changed. Within a
draw, viser sends nothing for a property set to its current value, so what stands still costs no
messages. It always draws the *latest* snapshot: frames in between are skipped (and counted),
never queued, so the view cannot fall behind the pipeline or slow it down. A browser that
connects gets the current state drawn at once.
"""

from __future__ import annotations

import logging
import math
import threading
import time
from typing import Any

import viser

from app.live.runtime import Runtime, Snapshot
from app.scene.bodies import BodiesLayer
from app.scene.camera import OVERVIEW
from app.scene.gui import PointbotGui
from app.scene.hallway import HallwayLayer
from app.scene.room import RoomLayer
from app.scene.schedule import DISPLAY_RATE_HZ, DrawSchedule
from app.scene.topview import TopViewLayer

log = logging.getLogger("pointbot.scene")


class SceneView:
    """Owns the viser server's scene and GUI for one runtime."""

    def __init__(
        self,
        server: viser.ViserServer,
        runtime: Runtime,
        max_rate_hz: float = DISPLAY_RATE_HZ,
    ) -> None:
        self.server = server
        self.runtime = runtime
        server.gui.configure_theme(control_width="medium", dark_mode=False)
        server.scene.set_up_direction("+z")
        # From behind the person (south): the room on the floor, the diagrams on the wall
        # behind it, all left of the GUI panel (app.scene.camera).
        server.initial_camera.position = OVERVIEW.position
        server.initial_camera.look_at = OVERVIEW.look_at
        server.initial_camera.fov = math.radians(OVERVIEW.fov_deg)
        self.room = RoomLayer(server)
        self.bodies = BodiesLayer(server)
        self.topview = TopViewLayer(server)
        map_json = runtime.robot.map_json if runtime.robot is not None else None
        self.hallway = HallwayLayer(server, map_json) if map_json is not None else None
        self.gui = PointbotGui(server, runtime)
        self.rendered = 0
        self.skipped = 0
        self.render_ms = 0.0
        self.render_ms_max = 0.0
        self.errors = 0
        self._version = -1
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.schedule = DrawSchedule(max_rate_hz)
        # viser also calls this for browsers that connected before it was registered.
        server.on_client_connect(lambda client: self.schedule.client_connected(client.client_id))
        server.on_client_disconnect(
            lambda client: self.schedule.client_disconnected(client.client_id)
        )
        self.draw(runtime.snapshot)

    def start(self) -> None:
        self._thread = threading.Thread(target=self._run, name="pointbot-scene", daemon=True)
        self._thread.start()

    def stop(self, timeout: float = 1.0) -> None:
        self._stop.set()
        self.schedule.wake()
        if self._thread is not None:
            self._thread.join(timeout)

    def stats(self) -> dict[str, Any]:
        return {
            "rendered": self.rendered,
            "skipped": self.skipped,
            "undrawn_no_client": self.schedule.undrawn_no_client,
            "render_ms": round(self.render_ms, 3),
            "render_ms_max": round(self.render_ms_max, 3),
            "errors": self.errors,
            "bodies_drawn": self.bodies.drawn,
            "bodies_hidden": self.bodies.hidden,
            "clients": len(self.server.get_clients()),
        }

    def draw(self, snapshot: Snapshot) -> None:
        """Draws one snapshot: every per-frame update batched into one atomic group."""
        started = time.perf_counter()
        config = snapshot.config
        with self.server.atomic():
            self.room.set_yaw(config.sensor.yaw_deg)
            self.bodies.update(snapshot.recognizer, config)
            self.topview.update(snapshot.recognizer, config)
            if self.hallway is not None and snapshot.robot is not None:
                self.hallway.update(snapshot.robot)
        self.gui.update(snapshot, self.stats(), set(self.bodies.noise))
        elapsed = (time.perf_counter() - started) * 1000.0
        self.render_ms = elapsed if self.rendered == 0 else 0.9 * self.render_ms + 0.1 * elapsed
        self.render_ms_max = max(self.render_ms_max, elapsed)
        self.rendered += 1
        if self._version >= 0 and snapshot.version > self._version + 1:
            self.skipped += snapshot.version - self._version - 1
        self._version = snapshot.version

    def _run(self) -> None:
        schedule = self.schedule
        while not self._stop.is_set():
            if not schedule.wait_for_viewer(0.5):
                continue  # nobody watching: nothing is drawn
            if schedule.take_redraw():  # a browser connected: draw the current state now
                snapshot = self.runtime.snapshot
                if self._version >= 0:
                    schedule.count_undrawn(snapshot.version - self._version - 1)
                self._version = snapshot.version - 1  # what came before was not skipped
            else:
                snapshot = self.runtime.wait_snapshot(self._version, 0.25)
                if snapshot.version == self._version:
                    continue  # no new frame within the wait (paused source, or stopping)
            drawn_at = time.monotonic()
            try:
                self.draw(snapshot)
            except Exception:  # the view must survive anything a frame brings
                self.errors += 1
                self._version = snapshot.version
                log.exception("scene update failed")
            schedule.pace(self._stop, drawn_at)
