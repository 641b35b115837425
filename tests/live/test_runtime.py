"""The pipeline loop and its event bus, without any server."""

from __future__ import annotations

import threading
import time

import pytest
from pydantic import ValidationError

from app.config import PointbotConfig, preset_config
from app.device.ingest import IngestSource
from app.live.bus import EventRecord
from app.live.runtime import EventBus, Runtime, flatten, nest
from app.pipeline.events import RobotPaused, RobotReset, RobotResumed
from app.pipeline.skeleton import Frame
from tests.server_support import WAIT_S, gesture


def test_bus_ids_increase_and_history_is_bounded():
    bus = EventBus(history=5)
    records = [bus.publish(RobotPaused(t=float(i))) for i in range(12)]
    assert [r.id for r in records] == list(range(1, 13))
    assert [e.event.t for e in bus.since(0, 100)] == [7.0, 8.0, 9.0, 10.0, 11.0]
    assert bus.oldest_id == 8 and bus.last_id == 12
    assert [e.id for e in bus.since(9, 2)] == [10, 11]
    assert bus.counts["robot_paused"] == 12
    assert records[3].to_json() == {
        "id": 4,
        "wall_time": records[3].wall_time,
        "type": "robot_paused",
        "t": 3.0,
    }


def test_bus_subscribers_get_every_event_and_a_failing_one_does_not_stop_others():
    bus = EventBus()
    seen: list[int] = []

    def broken(_: EventRecord) -> None:
        raise RuntimeError("view crashed")

    bus.subscribe(broken)
    unsubscribe = bus.subscribe(lambda e: seen.append(e.id))
    bus.publish(RobotPaused(t=1.0))
    bus.publish(RobotResumed(t=2.0))
    unsubscribe()
    bus.publish(RobotReset(t=3.0))
    assert seen == [1, 2]
    assert bus.subscriber_count == 1


def test_config_patches_are_validated_broadcast_and_applied_before_the_next_frame(tmp_path):
    runtime = Runtime(PointbotConfig(), IngestSource(), recordings_dir=tmp_path)
    heard: list[tuple[float, str]] = []
    runtime.on_config(lambda c, origin: heard.append((c.detection.hold_s, origin)))
    new = runtime.patch_config({"detection": {"hold_s": 0.4}}, origin="gui")
    assert new.detection.hold_s == 0.4 and heard == [(0.4, "gui")]
    assert runtime._recognizer.config.detection.hold_s == 1.0  # not yet: the loop applies it
    runtime.process_frame(Frame(0.0))
    assert runtime._recognizer.config.detection.hold_s == 0.4
    with pytest.raises(ValidationError):
        runtime.patch_config({"detection": {"hold_s": -1}})
    assert runtime.config.detection.hold_s == 0.4 and len(heard) == 1
    # An unchanged value is not a change.
    runtime.patch_config({"detection": {"hold_s": 0.4}})
    assert len(heard) == 1
    assert [e["type"] for e in runtime.bus.since(0)] == ["config_changed"]


def test_the_loop_runs_frames_through_and_survives_a_failing_source(tmp_path):
    class FlakySource(IngestSource):
        calls = 0

        def read(self, timeout=None):
            FlakySource.calls += 1
            if FlakySource.calls == 3:
                raise OSError("sensor unplugged for a moment")
            return super().read(timeout)

    source = FlakySource()
    runtime = Runtime(preset_config("paper"), source, recordings_dir=tmp_path)
    done = threading.Event()
    runtime.bus.subscribe(lambda e: done.set() if e["type"] == "pointing_started" else None)
    runtime.start()
    try:
        for frame in gesture(90.0).frames:
            source.submit_frame(frame)
        assert done.wait(WAIT_S)
    finally:
        runtime.stop()
    assert runtime.stats.loop_errors == 1
    assert "sensor unplugged" in runtime.stats.last_loop_error
    started = [e for e in runtime.bus.since(0) if e["type"] == "pointing_started"]
    assert started[0]["compass"] == "E"


def test_a_stream_that_restarts_resets_the_recognizer(tmp_path):
    runtime = Runtime(preset_config("paper"), IngestSource(), recordings_dir=tmp_path)
    g = gesture(0.0)
    for frame in g.frames:
        runtime.process_frame(frame)
    first = [e["type"] for e in runtime.bus.since(0)]
    for frame in g.frames:  # the same recording again: t jumps back to 0
        runtime.process_frame(frame)
    again = [e["type"] for e in runtime.bus.since(0)][len(first) :]
    assert runtime.stats.restarts == 1
    assert first.count("pointing_started") == again.count("pointing_started") == 1


def test_dotted_paths():
    assert nest("detection.hold_s", 1.5) == {"detection": {"hold_s": 1.5}}
    assert dict(flatten({"a": {"b": 1, "c": {"d": 2}}, "e": 3})) == {"a.b": 1, "a.c.d": 2, "e": 3}


def test_a_finite_source_ending_is_not_an_error(tmp_path):
    from app.device.frame_format import encode_frame, encode_header
    from app.device.replay import ReplaySource

    path = tmp_path / "short.jsonl"
    frames = gesture(0.0).frames
    path.write_text("\n".join([encode_header(), *map(encode_frame, frames)]) + "\n")
    runtime = Runtime(
        preset_config("paper"), ReplaySource(path, realtime=False), recordings_dir=tmp_path
    )
    runtime.start()
    try:
        deadline = time.monotonic() + WAIT_S
        while not runtime.stats.finished:
            assert time.monotonic() < deadline
            time.sleep(0.01)
        time.sleep(0.3)
    finally:
        runtime.stop()
    assert runtime.stats.frames == len(frames) and runtime.stats.loop_errors == 0
    assert runtime.snapshot.t == frames[-1].t
