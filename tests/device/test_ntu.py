"""NTU RGB+D ``.skeleton`` parsing on the real samples, and errors on broken files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.device.frame_format import FrameFormatError
from app.device.jitter import ma1_from_d2_lag1, measure_jitter
from app.device.ntu import read_ntu
from app.device.synthetic.sensor_model import MEASURED_JITTER_M, MEASURED_JITTER_SMOOTHING
from app.pipeline.skeleton import Joint

#: (frames, bodies per frame) of each sample, counted from the files' own headers.
EXPECTED = {
    "S001C001P001R001A011": (82, 1),
    "S001C003P008R002A058": (70, 2),
    "S002C001P003R001A003": (100, 1),
    "S003C001P015R001A034": (71, 1),
    "S004C002P003R001A017": (124, 1),
}


def test_every_sample_parses_with_its_frame_and_body_counts(ntu_files: list[Path]) -> None:
    assert {p.stem for p in ntu_files} == set(EXPECTED)
    for path in ntu_files:
        frames = list(read_ntu(path))
        count, bodies = EXPECTED[path.stem]
        assert len(frames) == count
        assert {len(f.bodies) for f in frames} == {bodies}
        assert frames[1].t - frames[0].t == pytest.approx(1 / 30)
        assert frames[-1].t == pytest.approx((count - 1) / 30)


def test_joint_order_is_kinect_v2(ntu_files: list[Path]) -> None:
    for path in ntu_files:
        for frame in read_ntu(path):
            for body in frame.bodies:
                j = body.joints
                # The head is above the shoulders, the shoulders above the hips and knees.
                assert j[Joint.Head, 1] > j[Joint.ShoulderLeft, 1]
                assert j[Joint.Head, 1] > j[Joint.ShoulderRight, 1]
                assert j[Joint.SpineShoulder, 1] > j[Joint.SpineMid, 1] > j[Joint.SpineBase, 1]
                # Facing the sensor, the person's left shoulder has the smaller X.
                assert j[Joint.ShoulderLeft, 0] < j[Joint.ShoulderRight, 0]
                assert 1.5 < j[Joint.SpineBase, 2] < 4.5


def test_first_joint_values_of_a_sample(ntu_files: list[Path]) -> None:
    path = next(p for p in ntu_files if p.stem == "S001C001P001R001A011")
    body = next(read_ntu(path)).bodies[0]
    assert body.id == "72057594037931648"
    assert body.joint(Joint.SpineBase) == pytest.approx([0.2058097, 0.1920515, 3.810989])
    assert body.tracking[Joint.ElbowLeft] == 1  # inferred in the file
    assert body.tracking[Joint.Head] == 2


def test_ntu_jitter_matches_the_sensor_model_defaults(ntu_files: list[Path]) -> None:
    """docs/device.md reports these numbers; the sensor model's defaults are them."""
    frames = [f for path in ntu_files for f in read_ntu(path)]
    report = measure_jitter(frames)
    for group, sigma in MEASURED_JITTER_M.items():
        assert report.sigma_m[group] == pytest.approx(sigma, rel=0.05, abs=2e-5), group
    assert report.sigma_m["torso"] < report.sigma_m["hands"] < report.sigma_m["fingers"]
    for group, a in MEASURED_JITTER_SMOOTHING.items():
        assert ma1_from_d2_lag1(report.d2_lag1[group]) == pytest.approx(a, abs=0.01), group
    # Not white noise: the SDK smooths (white would be -2/3), even for the still torso.
    assert all(-0.62 < r < -0.40 for r in report.d2_lag1.values())


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "broken.skeleton"
    path.write_bytes(text.replace("\n", "\r\n").encode())
    return path


def sample_text(ntu_files: list[Path]) -> str:
    path = next(p for p in ntu_files if p.stem == "S001C001P001R001A011")
    return path.read_bytes().decode().replace("\r\n", "\n")


def test_truncated_file_names_the_line(ntu_files: list[Path], tmp_path: Path) -> None:
    lines = sample_text(ntu_files).splitlines()
    path = write(tmp_path, "\n".join(lines[:100]) + "\n")
    frames = []
    with pytest.raises(FrameFormatError, match=r"broken.skeleton: line 101: file ends"):
        frames.extend(read_ntu(path))
    assert len(frames) == 3  # 27 lines per frame; the three complete frames came through


def test_corrupt_values_name_line_and_problem(ntu_files: list[Path], tmp_path: Path) -> None:
    lines = sample_text(ntu_files).splitlines()
    bad = list(lines)
    bad[6] = bad[6].replace("0.2213433", "abc", 1)
    with pytest.raises(FrameFormatError, match=r"line 7: a joint line has a non-number"):
        list(read_ntu(write(tmp_path, "\n".join(bad))))
    bad = list(lines)
    bad[3] = "24"
    with pytest.raises(FrameFormatError, match=r"line 4: expected 25 joints"):
        list(read_ntu(write(tmp_path, "\n".join(bad))))
    bad = list(lines)
    bad[0] = "eighty"
    with pytest.raises(FrameFormatError, match=r"line 1: expected the frame count"):
        list(read_ntu(write(tmp_path, "\n".join(bad))))
    bad = list(lines)
    bad[4] = " ".join(bad[4].split()[:11])
    with pytest.raises(FrameFormatError, match=r"line 5: a joint line has 12 values, got 11"):
        list(read_ntu(write(tmp_path, "\n".join(bad))))
    with pytest.raises(FrameFormatError, match=r"unexpected data after the 82 frames"):
        list(read_ntu(write(tmp_path, "\n".join(lines) + "\n1\n")))


def test_untracked_joints_become_absent(tmp_path: Path, ntu_files: list[Path]) -> None:
    lines = sample_text(ntu_files).splitlines()
    fields = lines[4].split()
    fields[-1] = "0"
    lines[4] = " ".join(fields)
    body = next(read_ntu(write(tmp_path, "\n".join(lines)))).bodies[0]
    assert np.isnan(body.joints[Joint.SpineBase]).all()
    assert body.tracking[Joint.SpineBase] == 0
