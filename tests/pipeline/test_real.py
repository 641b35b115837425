"""Regression on real people: the NTU RGB+D pointing clips and negatives the repository carries.

Every real A031 clip must be found under the default preset with its arm and heading within 15°
of its reference (labels.json), and the everyday-action clips must give no event at all.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from app.config import preset_config
from app.device.ntu import read_ntu
from app.pipeline.geometry import heading_difference_deg
from app.pipeline.recognizer import Recognizer
from tests.conftest import NTU_POINTING_DIR

LABELS = json.loads((NTU_POINTING_DIR / "labels.json").read_text(encoding="utf-8"))["clips"]


def replay(path: Path, preset: str = "robust") -> tuple[list[dict], Recognizer]:
    recognizer = Recognizer(preset_config(preset))  # type: ignore[arg-type]
    events = [e for f in read_ntu(path) for e in recognizer.process(f)]
    return events + recognizer.finish(), recognizer


def started(events: list[dict]) -> list[dict]:
    return [e for e in events if e["type"] == "pointing_started"]


def test_every_real_pointing_clip_is_found_with_its_arm_and_heading(
    ntu_pointing_files: list[Path],
) -> None:
    assert {p.stem for p in ntu_pointing_files} == set(LABELS)
    for path in ntu_pointing_files:
        label = LABELS[path.stem]
        events, _ = replay(path)
        first = started(events)
        assert len(first) == 1, path.stem
        event = first[0]
        assert event["arm"] == label["arm"]
        assert heading_difference_deg(event["heading_deg"], label["heading_deg"]) <= 15.0
        # Levelled, real people point up: +15..+26° on these clips (camera space: +6..+17°).
        assert 10.0 <= event["elevation_deg"] <= 30.0
        # Found within the held part, after one second of holding.
        held_from, held_to = label["held_frames"]
        frame = round(event["t"] * 30)
        assert held_from <= frame <= held_to
        assert event["detection_s"] == pytest.approx(1.0, abs=1e-6)
        # The clips end mid-gesture: the stream's end closes it.
        assert events[-1]["type"] == "pointing_ended"
        assert events[-1]["reason"] == "end_of_stream"


def test_robust_fires_no_later_than_two_frames_after_paper(
    ntu_pointing_files: list[Path],
) -> None:
    both = 0
    for path in ntu_pointing_files:
        robust = started(replay(path, "robust")[0])
        paper = started(replay(path, "paper")[0])
        if robust and paper:
            both += 1
            assert robust[0]["t"] - paper[0]["t"] <= 2 / 30 + 1e-9
    assert both >= 1  # the C003 clip, whose hand stays within 0.13 m of the shoulder


def test_the_paper_criterion_misses_real_pointing_above_the_band(
    ntu_pointing_files: list[Path],
) -> None:
    found = [bool(started(replay(p, "paper")[0])) for p in ntu_pointing_files]
    assert found.count(True) == 1


def test_real_everyday_actions_give_no_event(ntu_files: list[Path]) -> None:
    paper_events = 0
    for path in ntu_files:
        events, _ = replay(path)
        assert events == [], path.stem
        paper_events += len(started(replay(path, "paper")[0]))
    assert paper_events >= 2  # reading and rubbing hands fool the paper's criterion


def test_automatic_leveling_measures_the_ntu_setup_1_tilt(
    ntu_pointing_files: list[Path],
) -> None:
    """Setup 1's cameras are pitched down: the spines lean 15–18° toward the camera."""
    for path in ntu_pointing_files:
        _, recognizer = replay(path)
        angles = recognizer.sensor_tilt_deg()
        assert angles is not None
        pitch, roll = angles
        assert 13.0 <= pitch <= 20.0, path.stem
        assert abs(roll) <= 10.0


def test_levelling_agrees_across_cameras_better_than_camera_space() -> None:
    """C002 and C003 saw the same gesture at once: levelled, their elevations agree better."""
    clips = [NTU_POINTING_DIR / f"S001C00{c}P001R001A031.skeleton" for c in (2, 3)]

    def elevations(level: str) -> list[float]:
        config = preset_config("robust").patched({"sensor": {"level": level}})
        out = []
        for path in clips:
            recognizer = Recognizer(config)
            events = [e for f in read_ntu(path) for e in recognizer.process(f)]
            out.append(started(events)[0]["elevation_deg"])
        return out

    levelled, camera = elevations("auto"), elevations("off")
    assert abs(levelled[0] - levelled[1]) < abs(camera[0] - camera[1])
    assert min(levelled) > max(camera) - 1.0  # levelled, the people point up more
