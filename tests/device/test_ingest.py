"""The network ingest queue: validation with clear errors, drop-oldest, never blocking."""

from __future__ import annotations

import json
import threading

import pytest

from app.device.frame_format import FrameFormatError, encode_frame
from app.device.ingest import IngestSource
from app.pipeline.skeleton import Frame, Joint


def frame_obj(t: float, head=(0.0, 0.6, 2.0)) -> dict:
    return {"t": t, "bodies": [{"id": "7", "joints": {"Head": list(head)}}]}


def test_valid_frames_come_out_in_order() -> None:
    source = IngestSource()
    source.submit_obj(frame_obj(1.0))
    source.submit_line(json.dumps(frame_obj(1.1)))
    first, second = source.read(0), source.read(0)
    assert first is not None and second is not None
    assert (first.t, second.t) == (1.0, 1.1)
    assert first.bodies[0].joint(Joint.Head) == pytest.approx([0.0, 0.6, 2.0])
    assert source.read(timeout=0.01) is None
    status = source.status()
    assert status.frames == 2 and status.errors == 0 and status.detail["accepted"] == 2


@pytest.mark.parametrize(
    ("text", "problem"),
    [
        ('{"t": 1.0, "bodies": [', "malformed JSON"),
        ('{"t": 1.0, "bodies": [{"id": "1", "joints": {"Head": [0, 1]}}]}', "[x, y, z]"),
        ('{"t": 1.0, "bodies": [{"id": "1", "joints": {"Nose": [0, 1, 2]}}]}', "unknown joint"),
        ('{"t": 1.0, "bodies": [{"id": "1", "joints": {"Head": [0, NaN, 2]}}]}', "non-finite"),
        ('{"bodies": []}', "'t' must be a number"),
        ('{"t": 1.0, "bodies": [{"id": "1", "joints": {"Head": [0, 1600, 2]}}]}', "wrong units"),
    ],
)
def test_invalid_frames_are_rejected_with_a_clear_counted_error(text: str, problem: str) -> None:
    source = IngestSource()
    with pytest.raises(FrameFormatError) as caught:
        source.submit_line(text, where="ws message 3")
    assert problem in str(caught.value) and "ws message 3" in str(caught.value)
    status = source.status()
    assert status.errors == 1 and problem in (status.last_error or "")
    assert source.pending() == 0
    source.submit_obj(frame_obj(2.0))  # one bad frame does not poison the stream
    assert source.read(0) is not None


def test_time_must_increase() -> None:
    source = IngestSource()
    source.submit_obj(frame_obj(5.0))
    with pytest.raises(FrameFormatError, match=r"t=5.0 does not increase"):
        source.submit_obj(frame_obj(5.0))
    assert source.status().errors == 1 and source.pending() == 1


def test_overload_drops_the_oldest_and_counts() -> None:
    source = IngestSource(maxsize=3)
    for k in range(5):
        source.submit_obj(frame_obj(float(k)))
    assert source.pending() == 3
    assert [source.read(0).t for _ in range(3)] == [2.0, 3.0, 4.0]  # type: ignore[union-attr]
    status = source.status()
    assert status.frames_dropped == 2 and status.frames == 3


def test_producers_never_block_and_nothing_is_lost_unaccounted() -> None:
    source = IngestSource(maxsize=16)
    received: list[float] = []
    done = threading.Event()

    def consume() -> None:
        while not done.is_set() or source.pending():
            frame = source.read(timeout=0.01)
            if frame is not None:
                received.append(frame.t)

    consumer = threading.Thread(target=consume)
    consumer.start()
    for k in range(5000):  # far faster than the consumer: the queue overflows
        source.submit_frame(Frame(k * 0.001))
    done.set()
    consumer.join(timeout=10)
    assert not consumer.is_alive()
    status = source.status()
    assert len(received) + status.frames_dropped == 5000
    assert received == sorted(received) and received[-1] == pytest.approx(4.999)


def test_stop_wakes_a_blocked_reader() -> None:
    source = IngestSource()
    source.start()
    result: list[object] = ["pending"]
    reader = threading.Thread(target=lambda: result.__setitem__(0, source.read(None)))
    reader.start()
    source.stop()
    reader.join(timeout=5)
    assert not reader.is_alive() and result[0] is None


def test_json_lines_body_reports_each_line() -> None:
    header = {"format": "pointbot-frames", "version": 1, "joint_set": "azure_kinect"}
    azure = {"t": 1.0, "bodies": [{"id": 3, "joints": {"HEAD": [100.0, -600.0, 2000.0]}}]}
    body = "\n".join(
        [
            json.dumps(header),
            json.dumps(azure),
            '{"t": 1.1, "bodies": [{"id": 3, "joints": {"HEAD": [1, 2]}}]}',
            "",
            json.dumps({**azure, "t": 1.2}),
            "not json",
        ]
    )
    source = IngestSource()
    report = source.submit_text(body)
    assert (report.accepted, report.rejected) == (2, 2)
    assert report.errors[0].startswith("line 3:") and report.errors[1].startswith("line 6:")
    frame = source.read(0)
    assert frame is not None
    # Azure Kinect millimetres in its own axes, converted to Kinect v2 metres.
    assert frame.bodies[0].joint(Joint.Head) == pytest.approx([-0.1, 0.6, 2.0])
    assert source.status().errors == 2
    assert source.submit_text(b"\xff\xfe").rejected == 1


def test_encoded_frames_round_trip_through_ingest() -> None:
    from app.device.synthetic import VirtualOperator

    frames = VirtualOperator().point(30.0, t0=0.0).frames[:5]
    source = IngestSource()
    for frame in frames:
        source.submit_line(encode_frame(frame))
    out = [source.read(0) for _ in frames]
    assert all(o is not None and (o.bodies[0].joints == f.bodies[0].joints).all()
               for o, f in zip(out, frames, strict=True))  # fmt: skip


def test_connected_follows_recent_submissions() -> None:
    now = [0.0]
    source = IngestSource(idle_timeout_s=2.0, clock=lambda: now[0])
    assert not source.status().connected
    source.submit_obj(frame_obj(1.0))
    assert source.status().connected
    now[0] = 2.5
    assert not source.status().connected


def test_oversized_body_is_refused_whole() -> None:
    from app.device.ingest import MAX_BODY_FRAMES

    body = "\n".join(json.dumps(frame_obj(k * 0.01)) for k in range(MAX_BODY_FRAMES + 5))
    source = IngestSource()
    report = source.submit_text(body)
    assert report.accepted == 0 and "over the limit" in report.errors[0]
    assert source.pending() == 0 and source.status().errors == 1


def test_reads_after_stop_return_none_until_restarted() -> None:
    source = IngestSource()
    source.submit_obj(frame_obj(1.0))
    source.stop()
    assert source.read(0) is None and source.pending() == 1
    source.start()
    frame = source.read(0)
    assert frame is not None and frame.t == 1.0
