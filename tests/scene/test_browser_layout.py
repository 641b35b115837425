"""The 3D view as a new user first sees it: real headless Chromium at 1600 × 1000.

The scene's own geometry (the operator's joints, the pointing ray, the two boards) is projected
with the default camera's pinhole model; the screenshot confirms the projection (the ray's pink
and the operator's orange are where it says) and the boxes must lie left of the GUI panel,
inside the frame, without the room and the diagrams overlapping. The auto demo's virtual
operator must keep each gesture up for at least 2 s, and the last command stays drawn, faded.
"""

from __future__ import annotations

import io
import shutil
import tempfile
import time
from pathlib import Path

import httpx
import numpy as np
import pytest

from app.bench.scene import CHROMIUM
from app.bench.scene import CHROMIUM_FLAGS as FLAGS
from app.config import PointbotConfig
from app.scene.bodies import OPERATOR, RAY_COLOR
from app.scene.camera import OVERVIEW, board_corners, project, screen_box
from app.scene.coords import HALLWAY_POSITION, TOPVIEW_POSITION
from app.server import start_server
from tests.server_support import WAIT_S

pytestmark = pytest.mark.browser

WIDTH, HEIGHT = 1600, 1000
ARTIFACTS = Path(__file__).resolve().parents[2] / "artifacts"
Box = tuple[float, float, float, float]


@pytest.fixture(scope="module")
def page():
    if not Path(CHROMIUM).exists() and shutil.which("chromium") is None:
        pytest.skip("Debian's chromium is not installed (scripts/test installs it)")
    playwright_api = pytest.importorskip("playwright.sync_api")
    with playwright_api.sync_playwright() as p:
        chromium = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        tab = chromium.new_page(viewport={"width": WIDTH, "height": HEIGHT})
        tab.set_default_timeout(WAIT_S * 3 * 1000)
        yield tab
        chromium.close()


@pytest.fixture(scope="module")
def server():
    running = start_server(PointbotConfig(), "synthetic", recordings_dir=tempfile.mkdtemp())
    yield running
    running.stop()


def _events(server) -> list[dict]:
    with httpx.Client(base_url=server.api_url, timeout=WAIT_S, trust_env=False) as api:
        return api.get("/api/events", params={"limit": 2000}).json()["events"]


def _operator_gestures(server, since: int) -> list[tuple[float, float]]:
    """(start, end) frame times of the operator's gestures completed after event ``since``."""
    spans, start = [], None
    for event in _events(server):
        if event["id"] <= since:
            continue
        if event["type"] == "pointing_started" and event["body_id"] == "operator":
            start = event["t"]
        elif event["type"] == "pointing_ended" and start is not None:
            spans.append((start, event["t"]))
            start = None
    return spans


def _overlap(a: Box, b: Box) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _shown(color: np.ndarray) -> np.ndarray:
    """The colour the browser shows for a node colour (three.js encodes linear values as sRGB)."""
    linear = color.astype(np.float64) / 255.0
    srgb = np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * linear ** (1 / 2.4) - 0.055)
    return np.round(srgb * 255.0).astype(np.uint8)


def _near(image: np.ndarray, xy: np.ndarray, color: np.ndarray, radius: int, tol: int) -> int:
    """Pixels within ``radius`` of ``xy`` whose colour is within ``tol`` of ``color``."""
    x, y = round(float(xy[0])), round(float(xy[1]))
    patch = image[max(0, y - radius) : y + radius + 1, max(0, x - radius) : x + radius + 1, :3]
    return int((np.abs(patch.astype(int) - color.astype(int)).max(axis=2) <= tol).sum())


def _wait(predicate, what: str, timeout: float):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.02)
    raise AssertionError(f"timed out waiting for {what}")


def test_default_camera_frames_person_ray_and_both_diagrams_apart(page, server):
    from PIL import Image  # matplotlib (in the dev extra) brings Pillow

    scene = server.scene
    page.goto(server.viser_url)
    page.locator("canvas").first.wait_for()
    page.locator("button", has_text="Add passer-by").wait_for()
    panel_left = page.evaluate(
        """() => Math.min(...[...document.querySelectorAll("button, label")]
            .filter((e) => e.textContent.trim() === "Add passer-by")
            .map((e) => e.closest(".mantine-Paper-root, .mantine-Card-root, form, div")
                .getBoundingClientRect().left))"""
    )
    assert 900 < panel_left < WIDTH, panel_left
    page.mouse.move(5, HEIGHT - 5)  # no hover effects in the picture
    # The operator keeps pointing (manual mode), so that the picture can be taken however
    # slowly software WebGL draws on a busy machine; each heading is checked from the geometry.
    source = server.runtime.source
    headings = (315.0, 45.0, 90.0, 270.0, 0.0, 180.0, 135.0)
    source.set_heading(headings[0])
    source.hold(True)
    try:
        for heading in headings:
            source.set_heading(heading)
            _wait(lambda h=heading: _ray_heading_is(server, h), f"the ray at {heading}°", 30.0)
            _check_layout(server, panel_left, f"pointing {heading:.0f}°")
        # The panel shows what the source does, however it was told (here: not by the panel).
        gui = scene.gui
        _wait(lambda: gui.source_hold.value is True, "Keep pointing checked", 10.0)
        _wait(lambda: gui.source_mode.value == "manual", "Operator: manual", 10.0)
        # The picture agrees with the projection: pink along the last ray, orange on the body.
        rays = scene.bodies.rays.points.copy()
        ray = rays[0]
        along = ray[0] + np.outer(np.linspace(0.35, 0.95, 7), ray[1] - ray[0])
        pixels, _ = project(along, OVERVIEW, WIDTH, HEIGHT)
        image, shot, pink = np.zeros((HEIGHT, WIDTH, 3), np.uint8), b"", 0
        for _ in range(4):  # until the browser has caught up with the server
            shot = page.screenshot()
            image = np.asarray(Image.open(io.BytesIO(shot)).convert("RGB"))
            pink = sum(_near(image, xy, _shown(RAY_COLOR), 5, 45) > 0 for xy in pixels)
            if pink >= 5:
                break
        ARTIFACTS.mkdir(exist_ok=True)
        (ARTIFACTS / "viser_default_camera.png").write_bytes(shot)
        assert image.shape[:2] == (HEIGHT, WIDTH)
        assert pink >= 5, f"the ray's pink found at {pink} of 7 projected points"
        joints = scene.bodies.joints.batched_positions[:25]
        # Below the shoulder bands (translucent, they tint the chest): hips and knees.
        lower, _ = project(joints[[0, 13, 17]], OVERVIEW, WIDTH, HEIGHT)
        orange = sum(_near(image, xy, _shown(OPERATOR), 10, 80) > 0 for xy in lower)
        assert orange >= 2, f"the operator's orange found at {orange} of 3 projected joints"
    finally:
        source.hold(False)
        source.set_mode("auto")


def _ray_heading_is(server, heading: float) -> bool:
    gesture = server.runtime.snapshot.recognizer.gesture
    ray = server.scene.bodies.rays.points[0]
    if gesture is None or np.linalg.norm(ray[1] - ray[0]) < 1.0:
        return False
    return abs((gesture["heading_deg"] - heading + 180.0) % 360.0 - 180.0) < 12.0


def _check_layout(server, panel_left: float, what: str) -> None:
    scene = server.scene
    joints = scene.bodies.joints.batched_positions.copy()
    scales = scene.bodies.joints.batched_scales.copy()
    ray = scene.bodies.rays.points[0].copy()
    operator = joints[:25][scales[:25] > 0]
    assert len(operator) >= 20 and np.linalg.norm(ray[1] - ray[0]) > 1.0
    boxes = {
        "person": screen_box(operator, OVERVIEW, WIDTH, HEIGHT),
        "ray": screen_box(ray, OVERVIEW, WIDTH, HEIGHT),
        "top view": screen_box(
            board_corners(scene.topview.extent, TOPVIEW_POSITION), OVERVIEW, WIDTH, HEIGHT
        ),
        "hallway": screen_box(
            board_corners(scene.hallway.extent, HALLWAY_POSITION), OVERVIEW, WIDTH, HEIGHT
        ),
    }
    for name, box in boxes.items():
        assert box is not None, name
        left, top, right, bottom = box
        assert left >= 0 and top >= 0 and bottom <= HEIGHT, (what, name, box)
        assert right <= panel_left, (what, name, box, "under the GUI panel")
    person_h = boxes["person"][3] - boxes["person"][1]
    assert person_h >= 200, f"the person is only {person_h:.0f} px tall"
    for room in ("person", "ray"):
        for diagram in ("top view", "hallway"):
            assert not _overlap(boxes[room], boxes[diagram]), (what, room, diagram, boxes)
    assert not _overlap(boxes["top view"], boxes["hallway"]), (what, boxes)


def test_auto_demo_keeps_each_gesture_up_2_s_and_the_last_command_faded(page, server):
    scene = server.scene
    _wait(lambda: server.runtime.source.mode == "auto", "the auto demo", 10.0)
    since = server.runtime.bus.last_id
    _wait(lambda: len(_operator_gestures(server, since)) >= 3, "three auto-demo gestures", 120.0)
    spans = _operator_gestures(server, since)
    durations = [end - start for start, end in spans]
    assert min(durations) >= 2.0, durations
    # Between gestures the last one stays drawn, faded, where the live ray was.
    _wait(lambda: server.runtime.snapshot.recognizer.gesture is None, "a pause", 30.0)
    time.sleep(0.2)
    assert scene.bodies.last_ray.visible
    faded = scene.bodies.last_ray.points[0]
    assert np.linalg.norm(faded[1] - faded[0]) > 1.0
    assert (scene.bodies.rays.points == 0).all(), "no live ray while no one points"
