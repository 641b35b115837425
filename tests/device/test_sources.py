"""Every source behind one interface: the factory, the live synthetic source, the sensors."""

from __future__ import annotations

import math
import types
from pathlib import Path

import numpy as np
import pytest

from app.config import preset_config
from app.device import FrameSource, open_source, open_source_spec, parse_source_spec
from app.device.azure_kinect import AZURE_JOINT_COUNT, AzureKinectSource, azure_body
from app.device.frame_format import frame_from_obj
from app.device.ingest import IngestSource
from app.device.joint_sets import AZURE_KINECT_JOINTS
from app.device.kinect2_bridge import body_obj, kinect2_frame_obj
from app.device.replay import ReplaySource
from app.device.synthetic.live import LiveSyntheticSource
from app.device.synthetic.scenarios import ScenarioSource
from app.pipeline.recognizer import Recognizer
from app.pipeline.skeleton import JOINT_NAMES, Joint
from tests.device.test_recording import FakeClock


def test_factory_opens_every_source_by_name(tmp_path: Path) -> None:
    path = tmp_path / "r.jsonl"
    path.write_text('{"t": 0.0, "bodies": []}\n')
    sources = {
        "synthetic": open_source("synthetic", realtime=False),
        "scenario": open_source("scenario", scenario="everyday", realtime=False),
        "replay": open_source("replay", path=path),
        "ingest": open_source("ingest", maxsize=4),
        "azure-kinect": open_source("azure-kinect"),
    }
    assert isinstance(sources["synthetic"], LiveSyntheticSource)
    assert isinstance(sources["scenario"], ScenarioSource)
    assert isinstance(sources["replay"], ReplaySource)
    assert isinstance(sources["ingest"], IngestSource)
    assert isinstance(sources["azure-kinect"], AzureKinectSource)
    for source in sources.values():
        assert isinstance(source, FrameSource)
    with pytest.raises(ValueError, match="unknown source 'kinect'"):
        open_source("kinect")


def test_source_specs() -> None:
    assert parse_source_spec("synthetic") == ("synthetic", {})
    assert parse_source_spec("replay:a/b.jsonl") == ("replay", {"path": "a/b.jsonl"})
    assert parse_source_spec("data/x.skeleton") == ("replay", {"path": "data/x.skeleton"})
    assert parse_source_spec("scenario:passers-by") == ("scenario", {"scenario": "passers-by"})
    assert parse_source_spec("azure-kinect") == ("azure-kinect", {})
    with pytest.raises(ValueError, match="replay needs a file"):
        parse_source_spec("replay")
    with pytest.raises(ValueError, match="unknown source"):
        parse_source_spec("webcam")
    source = open_source_spec("scenario:walk-in-out", realtime=False)
    assert source.status().name == "scenario:walk-in-out"


def run(source: LiveSyntheticSource, seconds: float, recognizer: Recognizer) -> list[dict]:
    events = []
    for _ in range(round(seconds * source.fps)):
        frame = source.read()
        assert frame is not None
        events.extend(recognizer.process(frame))
    return events


@pytest.mark.parametrize("preset", ["paper", "robust"])
def test_live_controls_drive_the_recognizer(preset: str) -> None:
    source = LiveSyntheticSource(realtime=False, noise=False)
    recognizer = Recognizer(preset_config(preset))
    assert run(source, 1.0, recognizer) == []  # idle: nothing
    source.set_heading(60.0)
    source.set_speed_hand_height(0.1)
    source.trigger_gesture(hold_s=2.0)
    events = run(source, 4.5, recognizer)
    started = [e for e in events if e["type"] == "pointing_started"]
    assert len(started) == 1
    assert started[0]["heading_deg"] == pytest.approx(60.0, abs=1.0)
    assert started[0]["arm"] == "right"
    assert started[0]["speed"] == pytest.approx(2.5 + 0.1 * 2.5, abs=0.05)
    assert any(e["type"] == "pointing_ended" for e in events)
    # Hold indefinitely, retarget while pointing, switch arms.
    source.set_heading(-45.0)
    source.set_arm("left")
    source.start_pointing()
    events = run(source, 3.0, recognizer)
    started = [e for e in events if e["type"] == "pointing_started"]
    assert started and started[0]["arm"] == "left"
    assert started[0]["heading_deg"] == pytest.approx(315.0, abs=1.0)
    source.set_heading(-80.0)
    events = run(source, 1.5, recognizer)
    assert events and events[-1]["heading_deg"] == pytest.approx(280.0, abs=2.0)
    assert source.controls()["pointing"]
    source.stop_pointing()
    events = run(source, 1.5, recognizer)
    assert [e["type"] for e in events][-1] == "pointing_ended"
    assert not source.controls()["pointing"]


def test_live_passers_by_and_noise_toggle() -> None:
    source = LiveSyntheticSource(realtime=False, noise=True, seed=4)
    first = source.add_passer_by(z_m=3.0, speed_m_s=1.4)
    second = source.add_passer_by()
    assert (first, second) == ("passer-1", "passer-2")
    seen: set[str] = set()
    counts = []
    for _ in range(300):
        frame = source.read()
        assert frame is not None
        seen.update(b.id for b in frame.bodies)
        counts.append(len(frame.bodies))
    assert {"operator", "passer-1", "passer-2"} <= seen
    assert min(counts) == 1 and max(counts) >= 2  # walkers leave and enter the view
    assert source.remove_passer_by() == "passer-2"
    with pytest.raises(KeyError, match="no passer-by"):
        source.remove_passer_by("passer-9")
    assert source.remove_passer_by("passer-1") == "passer-1"
    assert source.remove_passer_by() is None
    source.set_noise(False)
    a, b = source.read(), source.read()
    assert a is not None and b is not None
    # Without noise the still operator's torso moves only by the slow sway: well under 1 mm.
    assert np.abs(a.bodies[0].joints - b.bodies[0].joints)[Joint.SpineMid].max() < 1e-3
    assert [body.id for body in a.bodies] == ["operator"]


def test_live_controls_validate() -> None:
    source = LiveSyntheticSource(realtime=False)
    with pytest.raises(ValueError, match="finite"):
        source.set_heading(math.nan)
    with pytest.raises(ValueError, match="arm must be"):
        source.set_arm("middle")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="unknown body"):
        LiveSyntheticSource(body="giant")


def test_live_source_paces_at_its_frame_rate() -> None:
    clock = FakeClock()
    source = LiveSyntheticSource(fps=30.0, noise=False, clock=clock, sleep=clock.sleep)
    start = clock.now
    frames = [source.read() for _ in range(31)]
    assert clock.now - start == pytest.approx(1.0)
    assert [f.t for f in frames if f is not None][:2] == pytest.approx([0.0, 1 / 30])
    assert source.status().frame_rate_hz == pytest.approx(30.0, rel=0.05)
    source.stop()
    assert source.read() is None and not source.status().running


def azure_sample() -> tuple[np.ndarray, np.ndarray]:
    positions = np.zeros((AZURE_JOINT_COUNT, 3))
    confidence = np.full(AZURE_JOINT_COUNT, 2)
    names = list(AZURE_KINECT_JOINTS)
    positions[names.index("HEAD")] = (120.0, -650.0, 2100.0)  # 12 cm right, 65 cm up (Y down)
    positions[names.index("SHOULDER_LEFT")] = (-180.0, -400.0, 2050.0)
    positions[names.index("HAND_RIGHT")] = (500.0, -380.0, 1800.0)
    confidence[names.index("HAND_RIGHT")] = 1  # low -> inferred
    confidence[names.index("FOOT_LEFT")] = 0  # none -> not tracked
    return positions, confidence


def test_azure_kinect_joint_mapping_and_conversion() -> None:
    positions, confidence = azure_sample()
    body = azure_body(5, positions, confidence)
    assert body.id == "5"
    # Millimetres -> metres; the Azure camera's X right / Y down -> Kinect v2's X left / Y up.
    assert body.joint(Joint.Head) == pytest.approx([-0.12, 0.65, 2.1])
    assert body.joint(Joint.ShoulderLeft) == pytest.approx([0.18, 0.40, 2.05])
    assert body.joint(Joint.HandRight) == pytest.approx([-0.5, 0.38, 1.8])
    assert body.tracking[Joint.HandRight] == 1 and body.tracking[Joint.Head] == 2
    assert np.isnan(body.joint(Joint.FootLeft)).all() and body.tracking[Joint.FootLeft] == 0
    with pytest.raises(ValueError, match="32 joints"):
        azure_body(1, positions[:25], confidence[:25])


@pytest.mark.parametrize(
    ("failure", "message"),
    [
        (SystemExit(1), "Azure Kinect SDK not found"),
        (ImportError("No module named 'pykinect_azure'"), "pip install 'pointbot[azure]'"),
        (RuntimeError("device 0 busy"), "RuntimeError: device 0 busy"),
    ],
)
def test_azure_kinect_without_sdk_reports_and_survives(
    failure: BaseException, message: str
) -> None:
    def loader() -> types.ModuleType:
        raise failure

    source = AzureKinectSource(loader=loader)
    source.start()  # must not raise, not even SystemExit
    assert source.read(timeout=0.0) is None
    status = source.status()
    assert not status.connected and status.errors == 1
    assert message in (status.last_error or "")
    source.stop()


def test_azure_kinect_real_import_is_guarded() -> None:
    """Whatever this machine has (usually no SDK), starting never raises."""
    source = AzureKinectSource()
    source.start()
    status = source.status()
    if not status.connected:
        assert status.last_error
    source.stop()


class _P:
    def __init__(self, x: float, y: float, z: float) -> None:
        self.x, self.y, self.z = x, y, z


class _J:
    def __init__(self, position: _P, state: int) -> None:
        self.Position, self.TrackingState = position, state


class _B:
    def __init__(self, tracking_id: int, tracked: bool, joints: list[_J]) -> None:
        self.tracking_id, self.is_tracked, self.joints = tracking_id, tracked, joints


def test_kinect2_bridge_conversion() -> None:
    """Sample values shaped like pykinect2's bodies; the output must be a valid frame."""
    joints = [_J(_P(0.01 * i, 0.5 - 0.02 * i, 2.0), 2) for i in range(25)]
    joints[Joint.HandLeft] = _J(_P(0.3, 0.4, 1.9), 1)
    joints[Joint.FootRight] = _J(_P(0.0, 0.0, 0.0), 0)
    bodies = [_B(72057594037931648, True, joints), _B(0, False, joints)]
    obj = kinect2_frame_obj(12.5, bodies)
    assert obj["t"] == 12.5 and len(obj["bodies"]) == 1
    body_json = obj["bodies"][0]
    assert body_json["id"] == "72057594037931648"
    assert "FootRight" not in body_json["joints"]
    assert body_json["tracking"]["HandLeft"] == 1
    frame = frame_from_obj(obj)
    body = frame.bodies[0]
    assert body.joint(Joint.Head) == pytest.approx([0.03, 0.44, 2.0])
    assert body.joint(Joint.HandLeft) == pytest.approx([0.3, 0.4, 1.9])
    assert body.tracking[Joint.HandLeft] == 1 and body.tracking[Joint.FootRight] == 0
    with pytest.raises(ValueError, match="25 joints"):
        body_obj(1, [(0, 0, 0)] * 24, [2] * 24)
    with pytest.raises(ValueError, match="tracking state"):
        body_obj(1, [(0, 0, 0)] * 25, [3] * 25)
    assert list(body_json["joints"])[:4] == list(JOINT_NAMES[:4])


def test_kinect2_bridge_script_explains_a_missing_sdk() -> None:
    import os
    import subprocess
    import sys

    pytest.importorskip("websockets")
    repo = Path(__file__).resolve().parents[2]
    try:
        import pykinect2  # type: ignore[import-not-found]  # noqa: F401

        pytest.skip("pykinect2 is installed here")
    except ImportError:
        pass
    result = subprocess.run(
        [sys.executable, str(repo / "examples" / "05_kinect2_bridge.py"), "--seconds", "0"],
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONPATH": str(repo)},
        timeout=60,
    )
    assert result.returncode == 2
    assert "pykinect2 is not available" in result.stderr


def test_live_everyday_action_fools_paper_but_not_robust() -> None:
    for preset, expected in (("paper", 1), ("robust", 0)):
        source = LiveSyntheticSource(realtime=False, noise=False)
        source.perform_action("clapping", duration_s=4.0)
        assert source.controls()["action"] == "clapping"
        events = run(source, 5.0, Recognizer(preset_config(preset)))
        assert sum(e["type"] == "pointing_started" for e in events) == expected
        assert source.controls()["action"] is None
        # Afterwards a real gesture works as usual.
        source.set_heading(20.0)
        source.trigger_gesture()
        events = run(source, 4.0, Recognizer(preset_config(preset)))
        started = [e for e in events if e["type"] == "pointing_started"]
        assert len(started) == 1 and started[0]["heading_deg"] == pytest.approx(20.0, abs=1.0)
    with pytest.raises(ValueError, match="unknown action"):
        source.perform_action("juggling")


def test_one_registry_serves_every_command() -> None:
    from app.config import PointbotConfig
    from app.device.registry import SOURCES, grammar, resolve
    from app.live.demo import DemoSource
    from app.robot_sim import Simulation, load_map

    assert grammar() == "synthetic, scenario[:SCENARIO], replay:PATH, ingest, azure-kinect"
    assert parse_source_spec("synthetic:manual") == ("synthetic", {"guided": False})
    assert parse_source_spec("live") == ("synthetic", {"guided": False})  # the older name
    assert resolve("ingest").entry.needs_server and not resolve("replay:x.jsonl").entry.synthetic
    with pytest.raises(ValueError, match="takes no argument"):
        parse_source_spec("ingest:4")
    # With a simulated robot, synthetic is the guided demo; without one, the plain person.
    config = PointbotConfig()
    sim = Simulation(load_map(), config)
    demo = open_source("synthetic", robot=sim, config=config, realtime=False)
    assert isinstance(demo, DemoSource) and demo.guided and demo.mode == "auto"
    manual = open_source("synthetic", robot=sim, config=config, guided=False, realtime=False)
    assert isinstance(manual, DemoSource) and not manual.guided and manual.mode == "manual"
    assert isinstance(open_source("synthetic", realtime=False), LiveSyntheticSource)
    assert list(SOURCES) == ["synthetic", "scenario", "replay", "ingest", "azure-kinect"]
