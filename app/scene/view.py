"""The viser view: builds the scene and the GUI once, then redraws the latest snapshot per frame.

A render thread waits for the runtime's next snapshot and draws it inside ``server.atomic()``,
so browsers apply a frame's updates together. It always draws the *latest* snapshot: when
drawing is slower than the source, frames are skipped (and counted), never queued, so the view
cannot fall behind the pipeline or slow it down.
"""

from __future__ import annotations

import logging
import threading
import time
from typing import Any

import viser

from app.live.runtime import Runtime, Snapshot
from app.scene.bodies import BodiesLayer
from app.scene.gui import PointbotGui
from app.scene.hallway import HallwayLayer
from app.scene.room import RoomLayer
from app.scene.topview import TopViewLayer

log = logging.getLogger("pointbot.scene")


class SceneView:
    """Owns the viser server's scene and GUI for one runtime."""

    def __init__(self, server: viser.ViserServer, runtime: Runtime) -> None:
        self.server = server
        self.runtime = runtime
        server.gui.configure_theme(control_width="medium", dark_mode=False)
        server.scene.set_up_direction("+z")
        # From behind the person (south), a little to the east: the person, the top view
        # (west) and the hallway (east) all in view, left of the GUI panel.
        server.initial_camera.position = (1.6, -7.6, 4.8)
        server.initial_camera.look_at = (1.35, -2.9, 0.2)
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
        self.draw(runtime.snapshot)

    def start(self) -> None:
        self._thread = threading.Thread(target=self._run, name="pointbot-scene", daemon=True)
        self._thread.start()

    def stop(self, timeout: float = 1.0) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout)

    def stats(self) -> dict[str, Any]:
        return {
            "rendered": self.rendered,
            "skipped": self.skipped,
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
        self.gui.update(snapshot, self.stats())
        elapsed = (time.perf_counter() - started) * 1000.0
        self.render_ms = elapsed if self.rendered == 0 else 0.9 * self.render_ms + 0.1 * elapsed
        self.render_ms_max = max(self.render_ms_max, elapsed)
        self.rendered += 1
        if self._version >= 0 and snapshot.version > self._version + 1:
            self.skipped += snapshot.version - self._version - 1
        self._version = snapshot.version

    def _run(self) -> None:
        while not self._stop.is_set():
            snapshot = self.runtime.wait_snapshot(self._version, 0.25)
            if snapshot.version == self._version:
                self._stop.wait(0.02)  # no new frame (or the runtime stopped): don't spin
                continue
            try:
                self.draw(snapshot)
            except Exception:  # the view must survive anything a frame brings
                self.errors += 1
                self._version = snapshot.version
                log.exception("scene update failed")
