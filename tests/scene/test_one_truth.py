"""One source of truth in the live view: the state sentence, the counts, noise, refusals."""

from __future__ import annotations

import numpy as np
import pytest
import viser

from app.config import PointbotConfig
from app.device.ingest import IngestSource
from app.live.robot_link import SimulationLink
from app.live.runtime import Runtime
from app.pipeline.recognizer import RecognizerState
from app.pipeline.skeleton import NUM_JOINTS, Body, Frame, Joint
from app.scene.bodies import REJECTED, SteadyVerdicts
from app.scene.describe import body_state, featured_body, in_view
from app.scene.view import SceneView
from tests.scene.test_view import _browser_sets, _FakeClient, _standing
from tests.server_support import gesture


@pytest.fixture
def view(tmp_path):
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    config = PointbotConfig()
    runtime = Runtime(
        config, IngestSource(), SimulationLink(config), source_name="test", recordings_dir=tmp_path
    )
    yield runtime, SceneView(server, runtime)
    server.stop()


def test_status_and_top_view_say_the_same_while_holding_and_pointing(view):
    runtime, scene = view
    g = gesture(45.0, body_id="op")
    said = set()
    for frame in g.frames:
        runtime.process_frame(frame)
        scene.topview.update(runtime.snapshot.recognizer, runtime.config)
        state = runtime.snapshot.recognizer
        sentence = body_state(featured_body(state))
        assert scene.topview.readout.text.splitlines()[0] == sentence
        said.add(sentence.split(":")[1].split()[0])
    assert {"holding", "pointing"} <= said


def _state(t: float, rejected: bool) -> RecognizerState:
    from app.pipeline.recognizer import BodyView

    body = BodyView(
        id="ghost", joints=np.zeros((NUM_JOINTS, 3)), tracking=np.full(NUM_JOINTS, 2, np.int8),
        rejected="too few joints" if rejected else None, is_operator=False, phase="idle",
        hold_progress=0.0, shoulder_y={}, gesture=None, stale=False,
    )  # fmt: skip
    return RecognizerState(t=t, operator_id=None, bodies=(body,), gesture=None)


def test_a_ghost_accepted_now_and_then_stays_drawn_as_noise():
    verdicts = SteadyVerdicts(hold_s=1.0)
    # Accepted in 1 frame out of 5, as a jumble of joints is: drawn as noise throughout.
    shown = [verdicts.update(_state(k / 30, rejected=k % 5 != 0)) for k in range(1, 60)]
    assert all("ghost" in s for s in shown)
    # Plausible for more than the hold: drawn by its verdict again.
    later = [verdicts.update(_state(2.0 + k / 30, rejected=False)) for k in range(40)]
    assert "ghost" in later[0] and "ghost" not in later[-1]


def test_counts_in_view_follow_what_is_drawn(view):
    runtime, scene = view
    noise = Body.from_arrays("noise", np.random.default_rng(0).uniform(-0.1, 0.1, (25, 3)) + 2.0)
    runtime.process_frame(Frame(0.0, (_standing("a", -1.0), _standing("b", 1.0), noise)))
    scene.draw(runtime.snapshot)
    counts = in_view(runtime.snapshot.recognizer, set(scene.bodies.noise))
    assert (counts.operator, counts.people, counts.rejected) == (0, 2, 1)
    heads = scene.bodies.joints.batched_colors.reshape(-1, NUM_JOINTS, 3)[:, int(Joint.Head)]
    assert sum((h == REJECTED).all() for h in heads[:3]) == counts.rejected


def test_a_refused_slider_drag_counts_once(view):
    runtime, scene = view
    handle = scene.gui.bindings.handles["speed.h_min_m"]
    client = _FakeClient()
    for value in (0.7, 0.8, 0.9, 0.9):  # one drag: several values, then the release
        _browser_sets(handle, value, client)
    assert runtime.config.speed.h_min_m == -0.6 and handle.value == -0.6
    assert runtime.input_errors.counts["config"] == 1
    assert len(client.notifications) == 1
