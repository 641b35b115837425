"""The scene benchmark on a short window: a real server, a real viser client process."""

from __future__ import annotations

import pytest

pytest.importorskip("app.server")
pytest.importorskip("viser")

from app.bench import scene


def test_thread_cpu_is_read_per_thread_name() -> None:
    cpu = scene._thread_cpu_s()
    assert "MainThread" in cpu
    assert cpu["MainThread"] > 0.0


def test_bench_scene_streams_six_bodies_to_a_client() -> None:
    result = scene.bench_scene(window_s=1.0, warmup_s=0.5)
    assert set(result) >= {"cpu_share", "cpu_ms_per_frame", "rendered_hz"}
    assert result["bodies"] == 6
    assert result["bodies_drawn"] == 6
    assert result["client_messages"] > 10 and result["client_mb"] > 0.0
    assert 10.0 < result["rendered_hz"] <= 31.0
    assert "pointbot-scene" in result["threads_cpu_share_with_scene"]
