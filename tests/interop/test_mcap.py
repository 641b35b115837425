"""MCAP recordings read back with the mcap library and its ROS 2 decoder; detect agrees."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("mcap_ros2")

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from app.config import PointbotConfig
from app.device.frame_format import FrameFormatError
from app.device.mcap_recording import EVENTS_TOPIC, FRAMES_TOPIC, RAY_TOPIC, TARGET_TOPIC
from app.device.recordings import read_recording
from app.recognize import recognize_recording
from tests.conftest import REPO_ROOT
from tests.interop.support import TARGET, write_site


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "app", *args], cwd=REPO_ROOT, capture_output=True, text=True,
        timeout=120,
    )  # fmt: skip


def _events(stdout: str) -> list[dict[str, object]]:
    rows = [json.loads(line) for line in stdout.splitlines() if line.strip()]
    for row in rows:
        row.pop("source")
    return rows


def test_convert_to_mcap_reads_back_every_frame_and_event(tmp_path: Path) -> None:
    paths = write_site(tmp_path, seconds=6.0, start_s=1.0)
    jsonl, mcap_path = paths["b"], tmp_path / "run.mcap"
    result = _cli(
        "convert", str(jsonl), "--out", str(mcap_path), "--config", str(paths["b-config"])
    )
    assert result.returncode == 0, result.stderr
    frames = list(read_recording(jsonl))
    config = PointbotConfig.load(paths["b-config"])
    expected_events = [
        e.to_json() for _, events in recognize_recording(jsonl, config) for e in events
    ]
    assert [e["type"] for e in expected_events] == [
        "operator_changed",
        "pointing_started",
        "pointing_ended",
    ]
    assert expected_events[-1]["reason"] == "end_of_stream"  # the file ends mid-gesture

    with mcap_path.open("rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert summary is not None
        schemas = {c.topic: summary.schemas[c.schema_id] for c in summary.channels.values()}
        assert schemas[FRAMES_TOPIC].encoding == "jsonschema"
        assert json.loads(schemas[FRAMES_TOPIC].data)["title"] == "pointbot.Frame"
        assert schemas[TARGET_TOPIC].name == "geometry_msgs/msg/PoseStamped"
        assert schemas[RAY_TOPIC].name == "visualization_msgs/msg/Marker"
        by_topic: dict[str, list[bytes]] = {}
        for _schema, channel, message in reader.iter_messages():
            by_topic.setdefault(channel.topic, []).append(message.data)
        decoded = list(reader.iter_decoded_messages(topics=[TARGET_TOPIC, RAY_TOPIC]))

    assert len(by_topic[FRAMES_TOPIC]) == len(frames) == 180
    first = json.loads(by_topic[FRAMES_TOPIC][0])
    assert first["t"] == frames[0].t
    assert first["bodies"][0]["joints"]["Head"] == frames[0].bodies[0].joints[3].tolist()
    events = [json.loads(data) for data in by_topic[EVENTS_TOPIC]]
    assert events == json.loads(json.dumps(expected_events))
    # One pointing start: one target pose and one ray, decoded as ROS 2 messages.
    assert [c.topic for _, c, _, _ in decoded] == [TARGET_TOPIC, RAY_TOPIC]
    pose = decoded[0][3]
    assert pose.header.frame_id == "map"
    assert [pose.pose.position.x, pose.pose.position.y] == pytest.approx(list(TARGET), abs=0.05)
    marker = decoded[1][3]
    assert [marker.points[1].x, marker.points[1].y] == pytest.approx(list(TARGET), abs=0.05)
    assert marker.points[0].z == pytest.approx(events[1]["map_ray"]["origin"][2], abs=1e-3)


def test_detect_gives_the_same_events_for_mcap_and_jsonl(tmp_path: Path) -> None:
    paths = write_site(tmp_path, seconds=6.0, start_s=1.0)
    mcap_path = tmp_path / "a.mcap"
    assert _cli("convert", str(paths["a"]), "--out", str(mcap_path)).returncode == 0
    from_jsonl = _cli("detect", str(paths["a"]))
    from_mcap = _cli("detect", str(mcap_path))
    assert from_jsonl.returncode == from_mcap.returncode == 0
    events = _events(from_jsonl.stdout)
    assert [e["type"] for e in events] == ["operator_changed", "pointing_started", "pointing_ended"]
    assert _events(from_mcap.stdout) == events


def test_record_writes_mcap_by_suffix_and_a_cut_file_keeps_its_chunks(tmp_path: Path) -> None:
    out = tmp_path / "scene.mcap"
    result = _cli("record", "--source", "scenario", "--fast", "--seconds", "8", "--out", str(out))
    assert result.returncode == 0, result.stderr
    frames = list(read_recording(out))
    assert len(frames) == 241  # t = 0 .. 8 s inclusive at 30 Hz
    # A crash leaves no summary: the complete chunks still replay, in order.
    data = out.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) * 2 // 3])
    survived = list(read_recording(cut))
    assert 0 < len(survived) < len(frames)
    assert [f.t for f in survived] == [f.t for f in frames[: len(survived)]]
    garbage = tmp_path / "bad.mcap"
    garbage.write_bytes(b"not an mcap file at all")
    with pytest.raises(FrameFormatError, match=r"bad\.mcap"):
        list(read_recording(garbage))
