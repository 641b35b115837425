"""The draw schedule: nobody watching means no draws, a connect asks for one, draws are paced."""

from __future__ import annotations

import threading
import time

import pytest

from app.scene.schedule import DrawSchedule


def test_no_viewer_means_no_draw_and_a_connect_asks_for_one() -> None:
    schedule = DrawSchedule(30.0)
    assert not schedule.wait_for_viewer(0.01)
    assert not schedule.take_redraw()
    schedule.client_connected(7)
    assert schedule.wait_for_viewer(0.0) and schedule.viewers == 1
    assert schedule.take_redraw() and not schedule.take_redraw()
    schedule.client_connected(8)
    schedule.client_disconnected(7)
    assert schedule.wait_for_viewer(0.0)
    schedule.client_disconnected(8)
    schedule.client_disconnected(8)  # a repeated disconnect does not go below zero
    assert schedule.viewers == 0 and not schedule.wait_for_viewer(0.01)


def test_a_connect_wakes_a_waiting_render_loop() -> None:
    schedule = DrawSchedule(30.0)
    threading.Timer(0.05, schedule.client_connected, args=(1,)).start()
    started = time.monotonic()
    assert schedule.wait_for_viewer(5.0)
    assert time.monotonic() - started < 4.0


def test_pacing_holds_draws_to_the_rate() -> None:
    schedule = DrawSchedule(20.0)
    stop = threading.Event()
    started = time.monotonic()
    for _ in range(5):
        drawn_at = time.monotonic()
        schedule.pace(stop, drawn_at)
    # Five periods of 50 ms at least (an upper bound would depend on the machine's load).
    assert time.monotonic() - started >= 5 * 0.05 - 1e-3


def test_undrawn_frames_are_counted_and_rate_must_be_positive() -> None:
    schedule = DrawSchedule()
    schedule.count_undrawn(12)
    schedule.count_undrawn(-3)
    assert schedule.undrawn_no_client == 12
    with pytest.raises(ValueError, match="max_rate_hz"):
        DrawSchedule(0.0)
