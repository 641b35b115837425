"""Recording and replay: exact round trips, durability under kill, truncation, pacing, looping."""

from __future__ import annotations

import itertools
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from app.device.frame_format import FrameFormatError, parse_frame_line, read_frames
from app.device.recorder import FrameRecorder
from app.device.replay import ReplaySource
from app.device.source import EndOfStream, iter_frames
from app.device.synthetic import SensorNoise
from app.device.synthetic.live import LiveSyntheticSource
from app.device.synthetic.scenarios import make_scenario, write_scenario
from app.pipeline.skeleton import Frame

REPO = Path(__file__).resolve().parents[2]


class FakeClock:
    """A clock that only moves when the code under test sleeps."""

    def __init__(self) -> None:
        self.now = 100.0
        self.sleeps: list[float] = []

    def __call__(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.sleeps.append(seconds)
        self.now += seconds


def assert_same_frames(a: list[Frame], b: list[Frame]) -> None:
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        assert x.t == y.t
        assert [body.id for body in x.bodies] == [body.id for body in y.bodies]
        for p, q in zip(x.bodies, y.bodies, strict=True):
            assert np.array_equal(p.joints, q.joints, equal_nan=True)
            assert np.array_equal(p.tracking, q.tracking)


@pytest.fixture
def noisy_scenario():
    noise = SensorNoise(untracked_prob=0.05)  # absent joints must survive the round trip too
    return make_scenario("passers-by", noise=noise, seed=3)


def test_record_then_replay_gives_the_same_frames(tmp_path: Path, noisy_scenario) -> None:
    path = tmp_path / "rec.jsonl"
    count = write_scenario(noisy_scenario, path)
    original = list(noisy_scenario.frames())
    assert count == len(original) > 500
    assert any(np.isnan(b.joints).any() for f in original for b in f.bodies)
    assert_same_frames(list(read_frames(path)), original)
    replayed = list(iter_frames(ReplaySource(path, realtime=False)))
    assert_same_frames(replayed, original)


def test_recorder_refuses_time_going_back(tmp_path: Path) -> None:
    with FrameRecorder(tmp_path / "r.jsonl") as recorder:
        recorder.write(Frame(1.0))
        with pytest.raises(ValueError, match="does not increase"):
            recorder.write(Frame(1.0))
    assert len(list(read_frames(tmp_path / "r.jsonl"))) == 1


def test_truncated_last_line_is_skipped_with_a_warning(tmp_path: Path) -> None:
    path = tmp_path / "cut.jsonl"
    write_scenario(make_scenario("pointing", headings=(45.0,)), path)
    full = list(read_frames(path))
    path.write_bytes(path.read_bytes()[:-40])  # a crash in the middle of the last line
    warnings: list[str] = []
    frames = list(read_frames(path, on_warning=warnings.append))
    assert len(frames) == len(full) - 1
    assert len(warnings) == 1 and "truncated last line skipped" in warnings[0]
    source = ReplaySource(path, realtime=False)
    assert len(list(iter_frames(source))) == len(full) - 1
    assert "truncated" in (source.status().last_error or "")


def test_corrupt_line_in_the_middle_is_an_error_naming_it(tmp_path: Path) -> None:
    path = tmp_path / "bad.jsonl"
    write_scenario(make_scenario("pointing", headings=(0.0,)), path)
    lines = path.read_text().splitlines(keepends=True)
    lines[10] = '{"t": 0.3, "bodies": [{"id": "x", "joints": {"Head": [1, 2]}}]}\n'
    path.write_text("".join(lines))
    source = ReplaySource(path, realtime=False)
    with pytest.raises(FrameFormatError, match=r"bad.jsonl: line 11: .*Head"):
        list(iter_frames(source))
    status = source.status()
    assert status.errors == 1 and "line 11" in (status.last_error or "")
    assert status.frames == 9


RECORD_FOREVER = """
import sys
from app.device.recorder import FrameRecorder
from app.device.synthetic.live import LiveSyntheticSource
src = LiveSyntheticSource(realtime=False, noise=True)
src.trigger_gesture()
with FrameRecorder(sys.argv[1]) as rec:
    while True:
        rec.write(src.read())
"""


def test_a_killed_recorder_loses_at_most_the_last_frame(tmp_path: Path) -> None:
    """SIGKILL at a random moment of the writing: every complete line replays, nothing else.

    The kill may land anywhere in a write, and the kernel may have written any prefix of the
    line by then, *including all of it but the newline*: that last line is then whole JSON, and
    the reader rightly keeps it. (The test used to count newlines only and failed when the kill
    fell exactly there.) What is on disk decides, so the verdict is the same wherever it lands.
    """
    path = tmp_path / "killed.jsonl"
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    child = subprocess.Popen([sys.executable, "-c", RECORD_FOREVER, str(path)], env=env)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if path.exists() and path.read_bytes().count(b"\n") > 300:
                break
            time.sleep(0.05)
        else:
            pytest.fail("the recorder did not write")
    finally:
        child.send_signal(signal.SIGKILL)
        child.wait()
    data = path.read_bytes()
    complete = data.count(b"\n") - 1  # minus the header
    tail = data[data.rfind(b"\n") + 1 :]
    warnings: list[str] = []
    frames = list(read_frames(path, on_warning=warnings.append))
    tail_is_a_frame = bool(tail) and _parses(tail)
    assert len(frames) == complete + tail_is_a_frame
    assert complete > 300
    assert len(warnings) == (1 if tail and not tail_is_a_frame else 0)
    assert all(b.t > a.t for a, b in itertools.pairwise(frames))
    # What was read is exactly what the (seeded, deterministic) source produced.
    source = LiveSyntheticSource(realtime=False, noise=True)
    source.trigger_gesture()
    expected = [source.read() for _ in frames]
    assert_same_frames(frames, [f for f in expected if f is not None])


def test_a_whole_last_line_without_its_newline_is_kept(tmp_path: Path) -> None:
    """The case the kill test hits rarely, made certain: cut exactly before the last newline."""
    path = tmp_path / "cut.jsonl"
    write_scenario(make_scenario("pointing", headings=(45.0,)), path)
    full = list(read_frames(path))
    path.write_bytes(path.read_bytes()[:-1])
    warnings: list[str] = []
    assert_same_frames(list(read_frames(path, on_warning=warnings.append)), full)
    assert warnings == []
    path.write_bytes(path.read_bytes()[:-1])  # one byte more: now it is cut off
    assert len(list(read_frames(path, on_warning=warnings.append))) == len(full) - 1
    assert len(warnings) == 1


def _parses(line: bytes) -> bool:
    try:
        parse_frame_line(line)
    except FrameFormatError:
        return False
    return True


def test_replay_paces_at_recorded_speed(tmp_path: Path) -> None:
    path = tmp_path / "p.jsonl"
    with FrameRecorder(path) as recorder:
        for k in range(5):
            recorder.write(Frame(10.0 + k * 0.1))
    clock = FakeClock()
    source = ReplaySource(path, clock=clock, sleep=clock.sleep)
    first = source.read()
    assert first is not None and first.t == 10.0 and clock.now == 100.0
    assert source.read(timeout=0.03) is None  # the next frame is due 0.1 s later
    assert clock.now == pytest.approx(100.03)
    frame = source.read()
    assert frame is not None and frame.t == pytest.approx(10.1)
    assert clock.now == pytest.approx(100.1)
    fast = ReplaySource(path, speed=2.0, clock=clock, sleep=clock.sleep)
    start = clock.now
    assert len(list(iter_frames(fast))) == 5
    assert clock.now - start == pytest.approx(0.2)  # 0.4 s of recording at double speed
    with pytest.raises(EndOfStream):
        fast.read()
    assert fast.status().finished and not fast.status().connected


def test_fast_replay_never_sleeps_and_loops_with_increasing_time(tmp_path: Path) -> None:
    path = tmp_path / "l.jsonl"
    with FrameRecorder(path) as recorder:
        for k in range(3):
            recorder.write(Frame(k / 30))
    clock = FakeClock()
    source = ReplaySource(path, realtime=False, loop=True, clock=clock, sleep=clock.sleep)
    times = [source.read().t for _ in range(9)]  # type: ignore[union-attr]
    assert times == pytest.approx([k / 30 for k in range(9)])
    assert clock.sleeps == []
    assert source.status().detail["passes"] == 2
    assert source.status().frames == 9


def test_replay_of_ntu_files(ntu_files: list[Path]) -> None:
    source = ReplaySource(ntu_files[0], realtime=False)
    frames = list(iter_frames(source))
    assert len(frames) == 82 and source.status().frames == 82
    assert source.status().frame_rate_hz == pytest.approx(30.0)


def test_missing_file_is_a_clear_error(tmp_path: Path) -> None:
    source = ReplaySource(tmp_path / "nope.jsonl")
    with pytest.raises(FileNotFoundError, match=r"nope\.jsonl: no such recording"):
        source.start()
    assert "no such recording" in (source.status().last_error or "")
    with pytest.raises(ValueError, match="unknown recording extension"):
        ReplaySource(tmp_path / "x.txt")
