"""The recognizer on exact skeletons: detection timing, tolerance, arms, release, operators."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.config import PointbotConfig, preset_config
from app.pipeline.pointing import PointingDetector
from app.pipeline.recognizer import Recognizer
from app.pipeline.skeleton import Body, Frame, Joint
from tests.poses import (
    HEAD_Y,
    SHOULDER_Y,
    elevation_for_dy,
    heading_vector,
    hold_sequence,
    skeleton,
)

RATE = 30.0


def run(frames: list[Frame], config: PointbotConfig | str = "paper") -> list[dict]:
    rec = Recognizer(preset_config(config) if isinstance(config, str) else config)
    events: list[dict] = []
    for frame in frames:
        events.extend(rec.process(frame))
    return events


def of_type(events: list[dict], kind: str) -> list[dict]:
    return [e for e in events if e["type"] == kind]


def pointing_from(t_raise: float, heading: float = 0.0, **kwargs) -> Callable[[float], Body]:
    def make(t: float) -> Body:
        arm = (heading, 90.0) if t >= t_raise - 1e-9 else (None, 0.0)
        return skeleton(right=arm, left_hand_y=HEAD_Y, **kwargs)

    return make


@pytest.mark.parametrize("preset", ["paper", "robust"])
@pytest.mark.parametrize("heading", [0, 45, 90, 135, 225, 270, 315])
def test_pointing_direction_exact(preset: str, heading: float) -> None:
    # The pose is held from the first frame, so even the filtered preset sees exact joints.
    frames = hold_sequence(lambda t: skeleton(right=(heading, 90.0), left_hand_y=HEAD_Y), 2.0)
    started = of_type(run(frames, preset), "pointing_started")
    assert len(started) == 1
    event = started[0]
    x, z = heading_vector(heading)
    assert event["direction"] == pytest.approx([x, z], abs=1e-9)
    assert event["heading_deg"] == pytest.approx(heading, abs=1e-7)
    assert event["arm"] == "right"
    assert event["body_id"] == "1"
    assert event["speed"] == pytest.approx(2.5, abs=1e-9)  # other hand at head height


def test_pointing_event_contents() -> None:
    frames = hold_sequence(lambda t: skeleton(right=(90.0, 90.0), left_hand_y=HEAD_Y + 0.3), 2.0)
    events = run(frames, "robust")
    assert [e["type"] for e in events] == ["operator_changed", "pointing_started"]
    assert events[0].to_json() == {
        "type": "operator_changed",
        "t": 1.0,
        "body_id": "1",
        "previous": None,
        "sensor_id": "sensor",
    }
    started = events[1]
    assert set(started.to_json()) == {
        "type",
        "t",
        "body_id",
        "arm",
        "direction",
        "heading_deg",
        "compass",
        "speed",
        "detection_s",
        "elevation_deg",
        "ray",
        "sensor_id",
        "map_ray",
        "map_direction",
        "map_heading_deg",
    }
    assert started["elevation_deg"] == pytest.approx(0.0, abs=1e-9)
    # Level sensor: the ray is the shoulder→hand line, from the right shoulder toward +X.
    assert started["ray"]["origin"] == pytest.approx([0.18, SHOULDER_Y, 2.0])
    assert started["ray"]["direction"] == pytest.approx([1.0, 0.0, 0.0], abs=1e-9)
    assert started["compass"] == "E"
    # The arm is horizontal: the ray runs east at shoulder height and never meets the floor.
    assert started["map_heading_deg"] == pytest.approx(90.0, abs=1e-3)
    assert started["map_direction"] == pytest.approx([1.0, 0.0], abs=1e-5)
    assert started["map_ray"]["direction"] == pytest.approx([1.0, 0.0, 0.0], abs=1e-5)
    assert started["map_ray"]["origin"][2] == pytest.approx(0.9 + 1.40, abs=1e-4)
    assert "map_floor_hit" not in started.to_json()
    assert started["speed"] == pytest.approx(3.25)
    assert started["t"] == pytest.approx(1.0)
    assert started["detection_s"] == pytest.approx(1.0)


@pytest.mark.parametrize("raise_frame", [0, 7, 15])
def test_hold_time_to_the_frame(raise_frame: int) -> None:
    frames = hold_sequence(pointing_from(raise_frame / RATE), 3.0)
    started = of_type(run(frames, "paper"), "pointing_started")
    assert len(started) == 1
    # Hand in the band at frame k; 1.0 s later is exactly frame k + 30.
    assert started[0]["t"] == frames[raise_frame + 30].t
    assert started[0]["detection_s"] == pytest.approx(1.0, abs=1e-9)


def test_hold_interrupted_restarts() -> None:
    def make(t: float) -> Body:
        lowered = 0.5 <= t < 0.6
        return skeleton(right=(None, 0.0) if lowered else (0.0, 90.0), left_hand_y=HEAD_Y)

    frames = hold_sequence(make, 3.0)
    started = of_type(run(frames, "paper"), "pointing_started")
    assert [e["t"] for e in started] == [frames[18 + 30].t]


@pytest.mark.parametrize("hold_s", [0.5, 1.5])
def test_configured_hold_time(hold_s: float) -> None:
    config = preset_config("paper").patched({"detection": {"hold_s": hold_s}})
    frames = hold_sequence(pointing_from(0.0), 3.0)
    started = of_type(run(frames, config), "pointing_started")
    assert started[0]["t"] == pytest.approx(hold_s, abs=1e-9)


@pytest.mark.parametrize(
    ("dy", "detected"),
    [(0.0, True), (0.125, True), (-0.125, True), (0.135, False), (-0.135, False), (0.3, False)],
)
def test_tolerance_boundaries(dy: float, detected: bool) -> None:
    elevation = elevation_for_dy(dy)
    frames = hold_sequence(lambda t: skeleton(right=(0.0, elevation), left_hand_y=HEAD_Y), 2.0)
    body = frames[0].bodies[0]
    assert body.joint(Joint.HandRight)[1] - SHOULDER_Y == pytest.approx(dy, abs=1e-9)
    assert bool(of_type(run(frames, "paper"), "pointing_started")) is detected


def test_configured_tolerance() -> None:
    config = preset_config("paper").patched({"detection": {"tolerance_m": 0.2}})
    frames = hold_sequence(
        lambda t: skeleton(right=(0.0, elevation_for_dy(0.18)), left_hand_y=HEAD_Y), 2.0
    )
    assert of_type(run(frames, config), "pointing_started")


def test_first_lifted_arm_points() -> None:
    def make(t: float) -> Body:
        right = (45.0, 90.0) if t >= 0.2 else (None, 0.0)
        left = (315.0, 90.0) if t >= 0.5 else (None, 0.0)
        return skeleton(right=right, left=left)

    started = of_type(run(hold_sequence(make, 2.0), "paper"), "pointing_started")
    assert [e["arm"] for e in started] == ["right"]
    assert started[0]["t"] == pytest.approx(0.2 + 1.0, abs=1e-9)


def test_both_lifted_together_the_further_reaching_arm_points() -> None:
    # Left straight out (long top-view reach); right raised but tilted up, so shorter reach.
    def make(t: float) -> Body:
        return skeleton(right=(45.0, elevation_for_dy(0.12)), left=(315.0, 90.0))

    started = of_type(run(hold_sequence(make, 2.0), "paper"), "pointing_started")
    assert [e["arm"] for e in started] == ["left"]
    assert started[0]["heading_deg"] == pytest.approx(315.0, abs=1e-7)


def test_speed_hand_height_sets_speed_and_updates() -> None:
    def make(t: float) -> Body:
        # The speed hand rises from 0.6 m below the head to 0.3 m above it over 1.5..3.5 s.
        h = -0.6 + 0.9 * min(max(t - 1.5, 0.0), 2.0) / 2.0
        return skeleton(right=(0.0, 90.0), left_hand_y=HEAD_Y + h)

    events = run(hold_sequence(make, 4.0), "paper")
    started = of_type(events, "pointing_started")[0]
    assert started["speed"] == pytest.approx(1.0, abs=1e-9)
    updates = of_type(events, "pointing_updated")
    speeds = [e["speed"] for e in updates]
    assert speeds == sorted(speeds)
    assert speeds[-1] == pytest.approx(3.25, abs=0.1)
    # Updates only when the speed moved by at least update_speed (0.1), not every frame.
    assert all(b - a >= 0.1 - 1e-9 for a, b in zip([1.0, *speeds], speeds, strict=False))
    assert len(updates) <= 23


def test_release_when_hand_lowered_with_hysteresis() -> None:
    def make(t: float) -> Body:
        if t < 1.5:
            dy = 0.0
        elif t < 2.0:
            dy = -0.16  # beyond the tolerance, inside tolerance + hysteresis: still pointing
        else:
            dy = -0.19  # beyond tolerance + hysteresis: released
        return skeleton(right=(0.0, elevation_for_dy(dy)), left_hand_y=HEAD_Y)

    frames = hold_sequence(make, 3.0)
    events = run(frames, "paper")
    ended = of_type(events, "pointing_ended")
    assert len(ended) == 1
    assert ended[0]["reason"] == "hand_lowered"
    assert ended[0]["t"] == frames[60].t
    assert ended[0]["duration_s"] == pytest.approx(1.0, abs=1e-9)


def test_tracking_lost_mid_gesture() -> None:
    def make(t: float) -> Body:
        body = skeleton(right=(0.0, 90.0), left_hand_y=HEAD_Y)
        if t >= 1.5:
            tracking = body.tracking.copy()
            tracking[[Joint.ElbowRight, Joint.HandRight]] = 0
            return Body(body.id, body.joints, tracking)
        return body

    frames = hold_sequence(make, 3.0)
    events = run(frames, "paper")
    ended = of_type(events, "pointing_ended")
    assert [e["reason"] for e in ended] == ["tracking_lost"]
    # Untracked from frame 45 (t=1.5); the 0.2 s grace ends at the first frame past 1.7 s.
    assert ended[0]["t"] == frames[52].t


def test_body_leaving_view_ends_gesture_and_releases_operator() -> None:
    frames = hold_sequence(pointing_from(0.0), 1.5)
    frames += [Frame(1.5 + k / RATE, ()) for k in range(90)]
    events = run(frames, "paper")
    kinds = [e["type"] for e in events]
    assert kinds == [
        "operator_changed",
        "pointing_started",
        "pointing_ended",
        "tracking_lost",
        "operator_changed",
    ]
    assert events[2]["reason"] == "body_lost"
    assert events[4].to_json() == {
        "type": "operator_changed",
        "t": events[4]["t"],
        "body_id": None,
        "previous": "1",
        "sensor_id": "sensor",
    }
    assert events[4]["t"] - frames[len(frames) - 91].t == pytest.approx(2.0, abs=1 / RATE + 1e-9)


def test_first_valid_pointer_becomes_operator_and_keeps_control() -> None:
    def make(t: float) -> list[Body]:
        a = skeleton(
            "a", x=-1.0, right=(0.0, 90.0) if t >= 0.5 else (None, 0.0), left_hand_y=HEAD_Y
        )
        b = skeleton(
            "b", x=1.0, right=(90.0, 90.0) if t >= 0.2 else (None, 0.0), left_hand_y=HEAD_Y
        )
        return [a, b]

    frames = [Frame(k / RATE, tuple(make(k / RATE))) for k in range(90)]
    events = run(frames, "robust")
    operators = of_type(events, "operator_changed")
    assert [e["body_id"] for e in operators] == ["b"]
    assert {e["body_id"] for e in events} == {"b"}  # a's gesture emits nothing


def test_noise_skeleton_cannot_become_operator() -> None:
    def make(t: float) -> list[Body]:
        ghost = skeleton("ghost", x=-1.0, right=(0.0, 90.0), left_hand_y=HEAD_Y)
        joints = ghost.joints.copy()
        joints[Joint.Head, 1] += 1.0  # a 1.7 m torso: not a person
        person = skeleton(
            "p", x=1.0, right=(90.0, 90.0) if t >= 0.5 else (None, 0.0), left_hand_y=HEAD_Y
        )
        return [Body("ghost", joints, ghost.tracking), person]

    frames = [Frame(k / RATE, tuple(make(k / RATE))) for k in range(90)]
    events = run(frames, "robust")
    assert [e["body_id"] for e in of_type(events, "operator_changed")] == ["p"]
    rec = Recognizer(preset_config("robust"))
    for frame in frames:
        rec.process(frame)
    views = {v.id: v for v in rec.state().bodies}
    assert views["ghost"].rejected is not None and "head-to-spine-base" in views["ghost"].rejected
    assert views["p"].is_operator and views["p"].phase == "pointing"


def test_operator_hand_over_after_lost_timeout() -> None:
    frames = [
        Frame(k / RATE, (skeleton("a", right=(0.0, 90.0), left_hand_y=HEAD_Y),)) for k in range(45)
    ]
    # a vanishes; b points meanwhile; b takes over only once a has been gone 2 s.
    for k in range(45, 150):
        frames.append(
            Frame(k / RATE, (skeleton("b", x=1.0, right=(90.0, 90.0), left_hand_y=HEAD_Y),))
        )
    events = run(frames, "robust")
    operators = of_type(events, "operator_changed")
    assert [(e["body_id"], e["previous"]) for e in operators] == [
        ("a", None),
        (None, "a"),
        ("b", None),
    ]
    assert operators[2]["t"] == operators[1]["t"]
    started_b = [e for e in of_type(events, "pointing_started") if e["body_id"] == "b"]
    assert started_b and started_b[0]["heading_deg"] == pytest.approx(90.0, abs=1e-7)


def test_sensor_yaw_rotates_headings() -> None:
    config = preset_config("robust").patched({"sensor": {"yaw_deg": 30.0}})
    frames = hold_sequence(lambda t: skeleton(right=(45.0, 90.0), left_hand_y=HEAD_Y), 2.0)
    started = of_type(run(frames, config), "pointing_started")
    assert started[0]["heading_deg"] == pytest.approx(75.0, abs=1e-7)


@pytest.mark.parametrize(
    ("method", "expected"),
    [("shoulder-hand", 0.0), ("elbow-hand", 0.0), ("head-hand", None)],
)
def test_ray_methods(method: str, expected: float | None) -> None:
    config = preset_config("paper").patched({"detection": {"ray_method": method}})
    frames = hold_sequence(lambda t: skeleton(right=(0.0, 90.0), left_hand_y=HEAD_Y), 2.0)
    event = of_type(run(frames, config), "pointing_started")[0]
    if expected is not None:
        assert event["heading_deg"] == pytest.approx(expected, abs=1e-7)
    else:
        # Head at x=0, right hand at x=0.18 (shoulder width), 0.62 m north: atan(0.18/0.62).
        assert event["heading_deg"] == pytest.approx(math.degrees(math.atan2(0.18, 0.62)), 1e-7)


@settings(max_examples=40, deadline=None)
@given(st.floats(-0.5, 0.5), st.floats(-1.0, 1.0), st.floats(1.0, 4.0), st.floats(0, 359))
def test_vertical_offset_and_position_do_not_change_the_heading(
    y_offset: float, x: float, z: float, heading: float
) -> None:
    if 150 < heading < 210:  # behind the body: not a pose anyone can hold
        heading = 90.0
    frames = hold_sequence(
        lambda t: skeleton(
            right=(heading, 90.0), left_hand_y=HEAD_Y + y_offset, x=x, z=z, y_offset=y_offset
        ),
        1.2,
    )
    started = of_type(run(frames, "robust"), "pointing_started")
    assert len(started) == 1
    assert math.hypot(*started[0]["direction"]) == pytest.approx(1.0, abs=1e-12)
    diff = (started[0]["heading_deg"] - heading + 180) % 360 - 180
    assert diff == pytest.approx(0.0, abs=1e-7)
    assert started[0]["speed"] == pytest.approx(2.5, abs=1e-9)


def test_recognizer_is_deterministic() -> None:
    rng = np.random.default_rng(7)
    frames = []
    for k in range(120):
        body = pointing_from(0.5, heading=30.0)(k / RATE)
        frames.append(
            Frame(
                k / RATE,
                (Body(body.id, body.joints + rng.normal(0, 0.01, (25, 3)), body.tracking),),
            )
        )
    assert run(frames, "robust") == run(frames, "robust")


def _with_arm_inferred(body: Body) -> Body:
    tracking = body.tracking.copy()
    tracking[[Joint.ElbowRight, Joint.WristRight, Joint.HandRight]] = 1  # inferred
    return Body(body.id, body.joints, tracking)


def test_arm_inferred_throughout_is_not_a_gesture_under_robust() -> None:
    frames = hold_sequence(
        lambda t: _with_arm_inferred(skeleton(right=(0.0, 90.0), left_hand_y=HEAD_Y)), 3.0
    )
    assert of_type(run(frames, "robust"), "pointing_started") == []
    assert len(of_type(run(frames, "paper"), "pointing_started")) == 1


def test_brief_inferred_episodes_neither_break_nor_delay_the_hold() -> None:
    def make(t: float) -> Body:
        body = skeleton(right=(0.0, 90.0), left_hand_y=HEAD_Y)
        # Inferred for 8 frames in the middle of the hold and on the completing frame.
        k = round(t * RATE)
        return _with_arm_inferred(body) if 10 <= k < 18 or k == 30 else body

    started = of_type(run(hold_sequence(make, 2.0), "robust"), "pointing_started")
    assert [e["t"] for e in started] == [pytest.approx(1.0)]


def test_pushing_pose_vetoes_only_while_it_lasts() -> None:
    # Both arms straight ahead: pushing. The left arm drops at 1.5 s; the right arm then needs a
    # fresh full hold, because the veto lasted longer than veto_grace_s. (The rise check is off:
    # the right arm never rose into its pose, see the next test.)
    def make(t: float) -> Body:
        left = (0.0, 90.0) if t < 1.5 else (None, 0.0)
        return skeleton(right=(0.0, 90.0), left=left)

    frames = hold_sequence(make, 4.0)
    config = preset_config("robust").patched({"detection": {"require_rise": False}})
    started = of_type(run(frames, config), "pointing_started")
    assert len(started) == 1
    # The last pushing frame is k = 44 (t = 1.467 s); the hold counts from there.
    assert started[0]["t"] == pytest.approx(44 / RATE + 1.0)
    assert started[0]["arm"] == "right"


def test_an_arm_left_out_after_a_push_is_not_pointing() -> None:
    # The same push under robust: the right arm stays out but never rose into the pose, so it is
    # not a gesture; lowered and raised again, it is.
    def make(t: float) -> Body:
        left = (0.0, 90.0) if t < 1.5 else (None, 0.0)
        right = (None, 0.0) if 3.0 <= t < 3.3 else (0.0, 90.0)
        return skeleton(right=right, left=left)

    started = of_type(run(hold_sequence(make, 5.0), "robust"), "pointing_started")
    assert [e["t"] for e in started] == [pytest.approx(99 / RATE + 1.0)]


def test_a_brief_symmetric_moment_only_delays() -> None:
    # The speed hand sweeps up through a stretched-forward pose for 3 frames mid-hold.
    def make(t: float) -> Body:
        k = round(t * RATE)
        left = (10.0, 90.0) if 12 <= k < 15 else (None, 0.0)
        return skeleton(right=(0.0, 90.0), left=left)

    started = of_type(run(hold_sequence(make, 2.0), "robust"), "pointing_started")
    assert [e["t"] for e in started] == [pytest.approx(1.0)]


def test_switching_arms_right_after_a_gesture_needs_no_fresh_rise() -> None:
    # The right arm points (risen from hanging); at 2 s it drops and the left hand, held up bent
    # as the speed hand, unfolds forward to point: a re-aim, not a push.
    bent = {"left": ((0.0, -0.2, -0.15), (0.05, 0.05, -0.25))}

    def make(t: float) -> Body:
        if t < 0.3:
            return skeleton(arms=bent)
        if t < 2.0:
            return skeleton(right=(0.0, 90.0), arms=bent)
        return skeleton(left=(315.0, 90.0))

    def unfold_only(t: float) -> Body:
        return skeleton(arms=bent) if t < 2.0 else skeleton(left=(315.0, 90.0))

    started = of_type(run(hold_sequence(make, 4.0), "robust"), "pointing_started")
    assert [e["arm"] for e in started] == ["right", "left"]
    # The same unfolding with no gesture before it is what a push looks like.
    assert of_type(run(hold_sequence(unfold_only, 4.0), "robust"), "pointing_started") == []


def test_a_detector_updated_without_a_separate_read_reads_its_arms_itself() -> None:
    """The recognizer reads every body before its contact check and updates only the bodies
    whose reading left something to do; a detector driven on its own (update alone) must come
    to the same gesture at the same frame, in the same phase every frame."""
    config = preset_config("robust")
    # Arms down, then pointing (the other hand raised for speed), both hands down, a hold
    # given up halfway, and down again.
    frames = [Frame(-0.5 + k / RATE, (skeleton(),)) for k in range(10)]
    frames += hold_sequence(pointing_from(0.5, heading=45.0), 2.5)
    frames += [Frame(3.0 + k / RATE, (skeleton(),)) for k in range(30)]
    frames += [Frame(4.0 + k / RATE, (skeleton(right=(90.0, 90.0)),)) for k in range(15)]
    frames += [Frame(4.5 + k / RATE, (skeleton(),)) for k in range(10)]
    alone, read_first, settled_skipped = PointingDetector(), PointingDetector(), PointingDetector()
    kinds_alone, kinds_read, kinds_skipped, pending, phases = [], [], [], [], []
    for frame in frames:
        body = frame.bodies[0]
        rows, states = body.joints.tolist(), body.tracking.tolist()
        a = alone.update(frame.t, rows, states, None, config)
        read_first.read(frame.t, rows, states, config.detection)
        b = read_first.update(frame.t, rows, states, None, config)
        pending.append(settled_skipped.read(frame.t, rows, states, config.detection))
        c = settled_skipped.update(frame.t, rows, states, None, config) if pending[-1] else None
        kinds_alone.append(None if a is None else (a.kind, a.gesture.heading_deg, alone.phase))
        kinds_read.append(None if b is None else (b.kind, b.gesture.heading_deg, read_first.phase))
        kinds_skipped.append(
            None if c is None else (c.kind, c.gesture.heading_deg, settled_skipped.phase)
        )
        assert alone.phase == read_first.phase == settled_skipped.phase
        phases.append(alone.phase)
    assert kinds_alone == kinds_read == kinds_skipped
    started = [k for k in kinds_alone if k is not None and k[0] == "started"]
    assert len(started) == 1 and started[0][1] == pytest.approx(45.0, abs=1.0)
    ended = [k for k in kinds_alone if k is not None and k[0] == "ended"]
    assert len(ended) == 1 and phases[-26:-11].count("holding") > 5 and phases[-1] == "idle"
    # Arms down at the start and the end: those frames were settled by the reading alone.
    assert pending[:10] == [False] * 10 and pending[-5:] == [False] * 5 and any(pending)
