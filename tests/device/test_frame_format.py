"""The JSONL frame format: round trips, joint sets, units, and located errors for bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from app.device.frame_format import (
    FrameFormatError,
    Header,
    encode_frame,
    encode_header,
    frame_from_obj,
    iter_frames,
    parse_frame_line,
    read_frames,
)
from app.pipeline.skeleton import INFERRED, JOINT_NAMES, NOT_TRACKED, TRACKED, Body, Frame, Joint


def sample_body(body_id: str = "7", seed: int = 0) -> Body:
    rng = np.random.default_rng(seed)
    joints = rng.uniform(-1.0, 2.0, (25, 3))
    joints[Joint.ThumbLeft] = np.nan
    tracking = np.full(25, TRACKED, np.int8)
    tracking[Joint.HandLeft] = INFERRED
    return Body.from_arrays(body_id, joints, tracking)


def test_round_trip_is_exact(tmp_path: Path) -> None:
    frames = [
        Frame(0.1 * k + 0.033, (sample_body("1", k), sample_body("2", k + 9))) for k in range(5)
    ]
    path = tmp_path / "rec.jsonl"
    path.write_text("\n".join([encode_header(), *map(encode_frame, frames)]) + "\n")
    back = list(read_frames(path))
    assert len(back) == 5
    for a, b in zip(frames, back, strict=True):
        assert a.t == b.t
        for ba, bb in zip(a.bodies, b.bodies, strict=True):
            assert ba.id == bb.id
            np.testing.assert_array_equal(ba.joints, bb.joints)
            np.testing.assert_array_equal(ba.tracking, bb.tracking)
    assert back[0].bodies[0].tracking[Joint.ThumbLeft] == NOT_TRACKED
    assert back[0].bodies[0].tracking[Joint.HandLeft] == INFERRED


def test_absent_null_and_untracked_joints() -> None:
    frame = parse_frame_line(
        '{"t": 1.5, "bodies": [{"id": 3, "joints": {"Head": [0.1, 1.6, 2.0], "Neck": null},'
        ' "tracking": {"Head": 1}}]}'
    )
    body = frame.bodies[0]
    assert body.id == "3"
    assert body.joint("Head").tolist() == [0.1, 1.6, 2.0]
    assert body.tracking[Joint.Head] == INFERRED
    assert np.isnan(body.joint("Neck")).all() and body.tracking[Joint.Neck] == NOT_TRACKED
    assert np.isnan(body.joints[Joint.SpineBase]).all()


def test_kinect_v1_names_map_onto_v2() -> None:
    header = Header(joint_set="kinect_v1")
    frame = parse_frame_line(
        '{"t": 0, "bodies": [{"id": "a", "joints": {"HipCenter": [0, 0.9, 2],'
        ' "ShoulderCenter": [0, 1.4, 2], "Spine": [0, 1.1, 2], "HandRight": [0.5, 1.4, 1.6]}}]}',
        1,
        header,
    )
    body = frame.bodies[0]
    assert body.joint(Joint.SpineBase).tolist() == [0, 0.9, 2]
    assert body.joint(Joint.SpineShoulder).tolist() == [0, 1.4, 2]
    assert body.joint(Joint.SpineMid).tolist() == [0, 1.1, 2]
    assert body.joint(Joint.HandRight).tolist() == [0.5, 1.4, 1.6]
    with pytest.raises(FrameFormatError, match="unknown joint 'SpineBase' for joint set kinect_v1"):
        parse_frame_line(
            '{"t": 0, "bodies": [{"id": "a", "joints": {"SpineBase": [0,0,1]}}]}', 4, header
        )


def test_azure_kinect_millimetres_and_axes() -> None:
    # Azure: X right, Y down, Z forward, mm, confidence 0..3.
    frame = frame_from_obj(
        {
            "t": 2.0,
            "joint_set": "azure_kinect",
            "bodies": [
                {
                    "id": 1,
                    "joints": {
                        "HEAD": [120.0, -450.0, 1800.0],
                        "HAND_RIGHT": [-300, 10, 1500],
                        "NOSE": [0, 0, 0],
                    },
                    "tracking": {"HEAD": 3, "HAND_RIGHT": 1},
                }
            ],
        }
    )
    body = frame.bodies[0]
    assert body.joint("Head") == pytest.approx([-0.12, 0.45, 1.8])
    assert body.joint("HandRight") == pytest.approx([0.3, -0.01, 1.5])
    assert body.tracking[Joint.Head] == TRACKED
    assert body.tracking[Joint.HandRight] == INFERRED
    # The nose has no Kinect v2 counterpart and is dropped.
    assert int((body.tracking > 0).sum()) == 2


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("{bad json", "line 9: malformed JSON"),
        ("[1, 2]", "line 9: a frame must be a JSON object, got list"),
        ('{"bodies": []}', "line 9: 't' must be a number of seconds, got None"),
        ('{"t": NaN, "bodies": []}', "line 9: 't' must be finite"),
        ('{"t": 1, "bodies": {}}', "line 9: 'bodies' must be a list"),
        ('{"t": 1, "bodies": [{"joints": {}}]}', "bodies[0]: 'id' must be a string or integer"),
        (
            '{"t": 1, "bodies": [{"id": "a", "joints": {"Head": [1, 2]}}]}',
            "bodies[0]: joint 'Head' must be [x, y, z] numbers, got [1, 2]",
        ),
        (
            '{"t": 1, "bodies": [{"id": "a", "joints": {"Head": [1, Infinity, 2]}}]}',
            "bodies[0]: joint 'Head' has a non-finite coordinate",
        ),
        (
            '{"t": 1, "bodies": [{"id": "a", "joints": {"Head": ["1", 2, 3]}}]}',
            "joint 'Head' must be [x, y, z] numbers",
        ),
        (
            '{"t": 1, "bodies": [{"id": "a", "joints": {"Nose": [1, 2, 3]}}]}',
            "bodies[0]: unknown joint 'Nose' for joint set kinect_v2",
        ),
        (
            '{"t": 1, "bodies": [{"id": "a", "joints": {"Head": [120, 1650, 2000]}}]}',
            "wrong units?",
        ),
        (
            '{"t": 1, "bodies": [{"id": "a", "joints": {}, "tracking": {"Head": 5}}]}',
            "tracking of 'Head' must be 0..2, got 5",
        ),
        (
            '{"t": 1, "bodies": [{"id": "a", "joints": {}}, {"id": "a", "joints": {}}]}',
            "duplicate body ids",
        ),
        ('{"t": 1, "bodies": [], "extra": 1}', "unknown frame keys: extra"),
        ('{"t": 1, "units": "cm", "bodies": []}', "units must be 'm' or 'mm'"),
    ],
)
def test_bad_lines_say_where_and_what(line: str, message: str) -> None:
    with pytest.raises(FrameFormatError) as info:
        parse_frame_line(line, 9)
    assert message in str(info.value)
    assert str(info.value).startswith("line 9")


def test_oversized_line_rejected_before_parsing() -> None:
    with pytest.raises(FrameFormatError, match="over the 262144 limit"):
        parse_frame_line("{" + " " * 300_000 + "}", 2)


def test_too_many_bodies() -> None:
    bodies = [{"id": str(i), "joints": {}} for i in range(17)]
    with pytest.raises(FrameFormatError, match="17 bodies, over the limit of 16"):
        frame_from_obj({"t": 0, "bodies": bodies})


def test_time_must_increase(tmp_path: Path) -> None:
    path = tmp_path / "r.jsonl"
    path.write_text(
        '{"t": 1.0, "bodies": []}\n{"t": 2.0, "bodies": []}\n{"t": 2.0, "bodies": []}\n'
    )
    with pytest.raises(FrameFormatError) as info:
        list(read_frames(path))
    assert str(info.value) == f"{path}: line 3: t=2.0 does not increase (previous t=2.0)"


def test_header_errors(tmp_path: Path) -> None:
    path = tmp_path / "r.jsonl"
    path.write_text('{"format": "pointbot-frames", "version": 2}\n')
    with pytest.raises(FrameFormatError, match=r"line 1: unsupported version 2"):
        list(read_frames(path))
    path.write_text('{"format": "pointbot-frames", "joint_set": "kinect_v9"}\n')
    with pytest.raises(FrameFormatError, match="joint_set must be one of"):
        list(read_frames(path))


def test_header_joint_set_applies_to_every_line(tmp_path: Path) -> None:
    path = tmp_path / "azure.jsonl"
    header = {"format": "pointbot-frames", "version": 1, "joint_set": "azure_kinect"}
    line = {"t": 0.5, "bodies": [{"id": "1", "joints": {"PELVIS": [0, 0, 2000]}}]}
    path.write_text(json.dumps(header) + "\n" + json.dumps(line) + "\n")
    (frame,) = read_frames(path)
    assert frame.bodies[0].joint("SpineBase").tolist() == [0.0, 0.0, 2.0]


def test_truncated_last_line_is_skipped_with_a_warning() -> None:
    good = encode_frame(Frame(0.0, (sample_body(),)))
    warnings: list[str] = []
    lines = [good + "\n", encode_frame(Frame(0.1, ())) + "\n", good[: len(good) // 2]]
    frames = list(iter_frames(lines, "cut.jsonl", on_warning=warnings.append))
    assert [f.t for f in frames] == [0.0, 0.1]
    assert len(warnings) == 1
    assert warnings[0].startswith("cut.jsonl: line 3: truncated last line skipped")


def test_corrupt_line_in_the_middle_is_an_error() -> None:
    lines = ['{"t": 0, "bodies": []}\n', '{"t": 1, "bod\n', '{"t": 2, "bodies": []}\n']
    with pytest.raises(FrameFormatError, match=r"x\.jsonl: line 2: malformed JSON"):
        list(iter_frames(lines, "x.jsonl"))


def test_every_v2_joint_name_is_accepted() -> None:
    joints = {name: [0.01 * i, 1.0, 2.0] for i, name in enumerate(JOINT_NAMES)}
    frame = frame_from_obj({"t": 0, "bodies": [{"id": "x", "joints": joints}]})
    assert frame.bodies[0].joints[:, 0] == pytest.approx([0.01 * i for i in range(25)])
