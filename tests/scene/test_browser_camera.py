"""``pointbot serve --source webcam:VIDEO`` drives the live scene, seen in a real headless Chromium.

The server is a real process as a user starts it; the video is made from a real photo, so
MediaPipe runs on every frame. The page must show the camera's report in the GUI, the API must
see the person, and ``/api/health`` must report the camera's resolution, rate and latency.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest

from app.bench.scene import CHROMIUM
from app.bench.scene import CHROMIUM_FLAGS as FLAGS
from tests.camera_support import cameraman_video, require_camera_extra
from tests.server_support import WAIT_S

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[2]
ARTIFACTS = REPO / "artifacts"


@pytest.fixture(scope="module")
def served(tmp_path_factory: pytest.TempPathFactory):
    require_camera_extra()
    folder = tmp_path_factory.mktemp("webcam")
    video = cameraman_video(folder / "cameraman.avi", frames=30)
    env = {**os.environ, "PYTHONPATH": str(REPO), "PYTHONUNBUFFERED": "1"}
    process = subprocess.Popen(
        [sys.executable, "-m", "app", "serve", "--source", f"webcam:{video}",
         "--port", "0", "--viser-port", "0", "--recordings", str(folder / "rec")],
        cwd=folder, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip
    api = viser = None
    lines: list[str] = []
    deadline = time.monotonic() + WAIT_S * 2
    assert process.stdout is not None
    while time.monotonic() < deadline and not (api and viser and "Ctrl-C" in lines[-1]):
        line = process.stdout.readline()
        if not line:
            break
        lines.append(line)
        api = api or (
            m.group(1) if (m := re.search(r"landing page\s+(http://\S+?)/?$", line)) else None
        )
        viser = viser or (
            m.group(1) if (m := re.search(r"\(viser\)\s+(http://\S+)", line)) else None
        )
    try:
        assert api and viser, "".join(lines)
        yield api, viser
    finally:
        process.terminate()
        try:
            process.wait(timeout=WAIT_S)
        except subprocess.TimeoutExpired:
            process.kill()


def _wait(predicate, what: str, timeout: float = WAIT_S):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if value := predicate():
            return value
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}")


def test_a_webcam_video_drives_the_live_scene(served):
    if not Path(CHROMIUM).exists() and shutil.which("chromium") is None:
        pytest.skip("Debian's chromium is not installed (scripts/test installs it)")
    playwright_api = pytest.importorskip("playwright.sync_api")
    api_url, viser_url = served
    with httpx.Client(base_url=api_url, timeout=WAIT_S, trust_env=False) as api:
        # The person in the video reaches the recognizer: a body with the cameraman's pose.
        def plausible_body():
            bodies = api.get("/api/state").json()["bodies"]
            return next((b for b in bodies if b["rejected"] is None), None)

        body = _wait(plausible_body, "the webcam's person, judged a plausible body")
        assert body["id"] == "1"
        assert body["tracking"]["HandRight"] == 2 and body["tracking"]["AnkleLeft"] == 0
        assert body["joints"]["Head"][1] > body["joints"]["SpineBase"][1] + 0.3

        # /api/health reports the camera: resolution, rate, capture -> event latency.
        health = _wait(
            lambda: (
                (h := api.get("/api/health").json())["source_status"]["detail"]["camera"][
                    "capture_to_event_ms"
                ]["p50"]
                is not None
                and h
            ),
            "a measured capture -> event latency",
        )
        assert health["source"] == "webcam" and health["status"] == "ok"
        camera = health["source_status"]["detail"]["camera"]
        assert camera["resolution"] == [512, 512] and camera["fps"] == 30.0
        assert 0 < camera["capture_to_event_ms"]["p50"] < 1000
        assert health["source_status"]["connected"] and health["source_status"]["errors"] == 0

        with playwright_api.sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
            try:
                page = browser.new_page(viewport={"width": 1280, "height": 800})
                page.set_default_timeout(WAIT_S * 3 * 1000)
                page.goto(viser_url)
                page.locator("canvas").first.wait_for()
                # The GUI's source line shows the camera report, updated live.
                report = page.get_by_text(re.compile(r"512×512 @ 30 fps · capture→frame \d+ ms"))
                report.first.wait_for()
                frames_before = api.get("/api/health").json()["frames"]
                _wait(
                    lambda: api.get("/api/health").json()["frames"] > frames_before + 15,
                    "frames still flowing while the page is open",
                )
                ARTIFACTS.mkdir(exist_ok=True)
                page.screenshot(path=str(ARTIFACTS / "webcam.png"))
                assert (ARTIFACTS / "webcam.png").stat().st_size > 10_000
                scene = api.get("/api/health").json()["scene"]
                assert scene["clients"] >= 1 and scene["errors"] == 0
            finally:
                browser.close()
