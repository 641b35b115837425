"""The fast path for well-formed frames and the full validator agree on any input.

For every body object, the fast path either declines (``None``) or builds exactly the body the
full validator builds; where the full validator raises, the fast path must decline, so the
error a user sees is always the full validator's.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.device import frame_fast, frame_format
from app.device.frame_format import FrameFormatError, Header, parse_frame_line
from app.jsonio import dumps
from app.pipeline.skeleton import JOINT_NAMES

_NAMES = st.sampled_from([*JOINT_NAMES, "Nose", "head", ""])
_COORD = st.one_of(
    st.floats(-25.0, 25.0),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-30, 30),
    st.integers(),
    st.booleans(),
    st.none(),
    st.text(max_size=3),
)
_JOINT = st.one_of(
    st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),  # the usual case
    st.lists(_COORD, min_size=0, max_size=4),
    st.none(),
    st.integers(),
    st.text(max_size=3),
    st.dictionaries(st.text(max_size=2), st.integers(), max_size=2),
)
_STATE = st.one_of(st.integers(-1, 3), st.booleans(), st.floats(0, 2), st.none(), st.integers())
_BODY_ID = st.one_of(st.text(max_size=70), st.integers(), st.booleans(), st.none(), st.floats())


def _body() -> st.SearchStrategy[object]:
    well_formed = st.fixed_dictionaries(
        {
            "id": st.text(min_size=1, max_size=8),
            "joints": st.dictionaries(
                st.sampled_from(JOINT_NAMES),
                st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
                max_size=25,
            ),
        },
        optional={
            "tracking": st.dictionaries(
                st.sampled_from(JOINT_NAMES), st.integers(0, 2), max_size=25
            )
        },
    )
    arbitrary = st.fixed_dictionaries(
        {},
        optional={
            "id": _BODY_ID,
            "joints": st.one_of(st.dictionaries(_NAMES, _JOINT, max_size=8), st.lists(_JOINT)),
            "tracking": st.one_of(st.dictionaries(_NAMES, _STATE, max_size=8), st.integers()),
            "extra": st.integers(),
        },
    )
    return st.one_of(well_formed, arbitrary, st.lists(st.integers(), max_size=2), st.none())


_HEADERS = st.sampled_from(
    [Header(), Header(units="mm"), Header(joint_set="kinect_v1"), Header(joint_set="azure_kinect")]
)


def _same_body(a, b) -> None:
    assert a.id == b.id
    np.testing.assert_array_equal(a.joints, b.joints)  # NaN where absent, in both
    assert a.joints.dtype == b.joints.dtype and a.tracking.dtype == b.tracking.dtype
    np.testing.assert_array_equal(a.tracking, b.tracking)


@settings(max_examples=600, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(obj=_body(), header=_HEADERS)
def test_fast_path_builds_what_the_validator_builds_or_declines(obj, header) -> None:
    fast = frame_fast.fast_body(obj, header)
    try:
        full = frame_format._validated_body(obj, "body", header)
    except FrameFormatError:
        assert fast is None, "the fast path accepted what the validator rejects"
        return
    if fast is not None:
        _same_body(fast, full)


@settings(max_examples=200, deadline=None)
@given(obj=_body())
def test_whole_lines_parse_the_same_through_json_text(obj) -> None:
    """Through JSON text (orjson first, then the standard library for what it refuses)."""
    line = dumps({"t": 1.0, "bodies": [obj]}) if _encodable(obj) else None
    if line is None:
        return
    try:
        frame = parse_frame_line(line)
    except FrameFormatError as error:
        with pytest.raises(FrameFormatError) as slow:
            frame_format._validated_body(obj, "line", Header())
        assert error.problem == slow.value.problem
        return
    _same_body(frame.bodies[0], frame_format._validated_body(obj, "frame", Header()))


def _encodable(obj) -> bool:
    """JSON keeps it as it is (no NaN, no huge integers, which text would change)."""
    try:
        from app.jsonio import loads

        return loads(dumps(obj)) == obj and not _has_nan(obj)
    except (TypeError, ValueError):
        return False


def _has_nan(obj) -> bool:
    if isinstance(obj, float):
        return math.isnan(obj)
    if isinstance(obj, dict):
        return any(_has_nan(v) for v in obj.values())
    if isinstance(obj, list):
        return any(_has_nan(v) for v in obj)
    return False


def test_the_fast_path_takes_canonical_bodies() -> None:
    body = {
        "id": "7",
        "joints": {"Head": [0.1, 1.6, 2.5], "HandRight": [0.4, 1.2, 2.1]},
        "tracking": {"Head": 2, "HandRight": 1},
    }
    fast = frame_fast.fast_body(body, Header())
    assert fast is not None
    assert fast.joints[3].tolist() == [0.1, 1.6, 2.5] and fast.tracking[11] == 1
    assert np.isnan(fast.joints[0]).all() and fast.tracking[0] == 0
    # An integer id, a null joint or millimetres go to the full validator.
    assert frame_fast.fast_body({**body, "id": 7}, Header()) is None
    assert frame_fast.fast_body({**body, "joints": {"Head": None}}, Header()) is None
    assert frame_fast.fast_body(body, Header(joint_set="kinect_v1")) is None


_FRAME = st.one_of(
    st.fixed_dictionaries(
        {"t": st.floats(0, 1e6), "bodies": st.lists(_body(), max_size=3)},
    ),
    st.fixed_dictionaries(
        {},
        optional={
            "t": st.one_of(st.floats(allow_nan=True), st.integers(), st.booleans(), st.text()),
            "bodies": st.one_of(st.lists(_body(), max_size=3), st.integers(), st.none()),
            "units": st.sampled_from(["m", "mm", "km"]),
            "extra": st.integers(),
        },
    ),
    st.lists(st.integers(), max_size=2),
)


def _without_fast_path():
    from unittest import mock

    return mock.patch.multiple(
        frame_format,
        fast_frame=lambda *_: None,
        fast_body=lambda *_: None,
        fast_line=lambda *_: None,
    )


def _outcome(call):
    try:
        frame = call()
    except FrameFormatError as error:
        return ("error", str(error))
    return (
        "frame",
        frame.t,
        [(b.id, b.joints.tobytes(), b.tracking.tobytes()) for b in frame.bodies],
    )


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(obj=_FRAME, header=_HEADERS)
def test_frames_come_out_the_same_with_or_without_the_fast_path(obj, header) -> None:
    fast = _outcome(lambda: frame_format.frame_from_obj(obj, "frame", header))
    with _without_fast_path():
        full = _outcome(lambda: frame_format.frame_from_obj(obj, "frame", header))
    assert fast == full


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(frames=st.lists(_FRAME, min_size=1, max_size=4))
def test_streams_of_lines_come_out_the_same_with_or_without_the_fast_path(frames) -> None:
    lines = [dumps(f) + "\n" for f in frames if _encodable(f)]

    def read():
        out = list(frame_format.iter_frames(lines, source="s"))
        return [_outcome(lambda f=f: f) for f in out]

    def outcome():
        try:
            return read()
        except FrameFormatError as error:
            return ("error", str(error))

    fast = outcome()
    with _without_fast_path():
        full = outcome()
    assert fast == full


def test_read_frames_hands_over_every_frame_before_a_bad_line(tmp_path) -> None:
    from app.pipeline.skeleton import Body, Frame

    body = Body.from_arrays("1", np.arange(75, dtype=float).reshape(25, 3) / 100.0)
    lines = [frame_format.encode_frame(Frame(k / 30.0, (body,))) for k in range(150)]
    lines.insert(100, '{"t": "soon"}')
    path = tmp_path / "r.jsonl"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    seen = []
    with pytest.raises(FrameFormatError, match="line 101: 't' must be a number"):
        for frame in frame_format.read_frames(path):
            seen.append(frame.t)
    assert seen == [k / 30.0 for k in range(100)]
