"""A real headless Chromium (Debian's, driven by Playwright) on the live viser view."""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import httpx
import pytest

from app.bench.scene import CHROMIUM
from app.bench.scene import CHROMIUM_FLAGS as FLAGS
from app.config import PointbotConfig
from app.server import start_server
from tests.server_support import WAIT_S

pytestmark = pytest.mark.browser

ARTIFACTS = Path(__file__).resolve().parents[2] / "artifacts"


@pytest.fixture(scope="module")
def browser():
    if not Path(CHROMIUM).exists() and shutil.which("chromium") is None:
        pytest.skip("Debian's chromium is not installed (scripts/test installs it)")
    playwright_api = pytest.importorskip("playwright.sync_api")
    with playwright_api.sync_playwright() as p:
        chromium = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield chromium
        chromium.close()


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory):
    running = start_server(
        PointbotConfig(), "synthetic", recordings_dir=tmp_path_factory.mktemp("recordings")
    )
    yield running
    running.stop()


def _wait(predicate, what: str, timeout: float = WAIT_S):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


LABELS = ("Preset", "Tolerance (m)", "Hold time (s)", "Ray", "V max (px/s)", "Controller",
          "Heading (°)", "Sensor noise")  # fmt: skip
BUTTONS = ("Pause", "Reset", "Point", "Add passer-by", "Start recording")

# Software WebGL on a busy machine makes every Playwright round trip slow, so the page is asked
# few, larger questions: one script per check, and waits that poll inside the page.
_MISSING = """([labels, buttons]) => {
    const texts = new Set([...document.querySelectorAll("label, button")]
        .map((e) => e.textContent.trim()));
    return [...labels, ...buttons].filter((t) => !texts.has(t));
}"""
_THUMB = """(label) => {
    const l = [...document.querySelectorAll("label")].find((e) => e.textContent === label);
    return l && document.getElementById(l.htmlFor).querySelector("[role=slider]");
}"""


def _slider_value(page, label: str) -> str | None:
    return page.evaluate(f"(label) => ({_THUMB})(label)?.getAttribute('aria-valuenow')", label)


def test_viser_page_controls_move_the_config_both_ways(browser, server):
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    page.set_default_timeout(WAIT_S * 3 * 1000)
    api = httpx.Client(base_url=server.api_url, timeout=WAIT_S, trust_env=False)
    try:
        page.goto(server.viser_url)
        page.locator("canvas").first.wait_for()
        # The tuning folders start collapsed (demo controls first): open Detection.
        page.get_by_text("Detection", exact=True).click()
        hold_label = page.locator("label", has_text="Hold time (s)")
        hold_label.wait_for()
        hold_label.scroll_into_view_if_needed()  # the panel scrolls: Detection is below the fold
        page.wait_for_timeout(600)  # the folder's opening animation
        assert page.evaluate(_MISSING, [list(LABELS), list(BUTTONS)]) == []
        assert _slider_value(page, "Hold time (s)") == "1"

        # Move the slider in the page: click its track at 30 % (of 0..5 s). (Not by keyboard:
        # viser's camera also listens to the arrow keys.) The panel above it changes height
        # with the live status, so the click goes to the element, positioned when it is made.
        track = page.evaluate_handle(
            f"""(label) => ({_THUMB})(label).closest(".mantine-Slider-root")
                .querySelector(".mantine-Slider-track")""",
            "Hold time (s)",
        ).as_element()
        assert track is not None
        box = track.bounding_box()
        assert box is not None
        track.click(position={"x": 0.3 * box["width"], "y": box["height"] / 2})
        hold = _wait(
            lambda: (v := api.get("/api/config").json()["detection"]["hold_s"]) != 1.0 and v,
            "the slider's value in GET /api/config",
            timeout=WAIT_S * 3,
        )
        assert hold == pytest.approx(1.5, abs=0.25)
        assert f"{hold:g}" == _slider_value(page, "Hold time (s)")
        assert server.runtime.config.detection.hold_s == hold
        kinds = api.get("/api/events", params={"limit": 1000}).json()["events"]
        assert any(e["type"] == "config_changed" and e["origin"] == "gui" for e in kinds)

        # And the reverse: a PATCH moves the sliders in the open page.
        patch = {"detection": {"hold_s": 0.45, "tolerance_m": 0.2}}
        assert api.patch("/api/config", json=patch).status_code == 200
        page.wait_for_function(
            f"""() => {{
                const value = (label) => ({_THUMB})(label)?.getAttribute("aria-valuenow");
                return value("Hold time (s)") === "0.45" && value("Tolerance (m)") === "0.2";
            }}"""
        )

        # Let the demo run until the virtual operator has pointed, then keep a screenshot.
        _wait(
            lambda: any(
                e["type"] == "pointing_started"
                for e in api.get("/api/events", params={"limit": 1000}).json()["events"]
            ),
            "the virtual operator's first gesture",
        )
        ARTIFACTS.mkdir(exist_ok=True)
        page.mouse.move(5, 795)  # no hover tooltip in the picture
        page.evaluate(
            "() => document.querySelectorAll('.mantine-Notification-closeButton')"
            ".forEach((b) => b.click())"
        )
        page.screenshot(path=str(ARTIFACTS / "viser.png"))
        assert (ARTIFACTS / "viser.png").stat().st_size > 10_000
        health = api.get("/api/health").json()
        assert health["scene"]["clients"] >= 1 and health["scene"]["errors"] == 0
    finally:
        api.close()
        page.close()


def test_landing_page_links_to_the_real_viser_port_and_shows_live_events(browser, server):
    page = browser.new_page()
    try:
        page.goto(server.api_url + "/")
        link = page.locator("#viser-link")
        _wait(lambda: link.get_attribute("href") not in (None, "#"), "the viser link")
        assert link.get_attribute("href").rstrip("/") == server.viser_url
        page.locator("#ws-state", has_text="live").wait_for(timeout=WAIT_S * 1000)
        server.runtime.patch_config({"speed": {"v_max": 7.0}}, origin="test")
        mine = page.locator("#events li.config_changed", has_text="config_changed (test)")
        mine.wait_for(timeout=WAIT_S * 1000)
        assert mine.count() == 1
    finally:
        page.close()
