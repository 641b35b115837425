"""The scene benchmark on a short window: a real server, no client, then headless Chromium."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("app.server")
pytest.importorskip("viser")

from app.bench import scene


def test_thread_cpu_is_read_per_thread_name() -> None:
    cpu = scene._thread_cpu_s()
    assert "MainThread" in cpu
    assert cpu["MainThread"] > 0.0


@pytest.mark.browser
def test_bench_scene_draws_nothing_unwatched_and_streams_six_bodies_to_chromium() -> None:
    if not Path(scene.CHROMIUM).exists():
        pytest.skip("Debian's chromium is not installed (scripts/test installs it)")
    pytest.importorskip("playwright.sync_api")
    result = scene.bench_scene(window_s=1.5, warmup_s=1.0)
    assert set(result) >= {"cpu_share", "cpu_ms_per_frame", "rendered_hz"}
    assert result["bodies"] == 6
    assert result["bodies_drawn"] == 6
    assert result["rendered_hz_no_client"] == 0.0
    assert "pointbot-scene" not in result["threads_cpu_share_no_client"]
    assert result["client_messages"] > 10 and result["client_mb"] > 0.0
    assert 10.0 < result["rendered_hz"] <= 31.0
    assert "pointbot-scene" in result["threads_cpu_share_with_scene"]
    assert result["server_cpu_share_no_client"] > 0.0
