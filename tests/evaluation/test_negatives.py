"""``pointbot eval negatives``: false positives per minute, per file and preset."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from app.cli import app
from app.device.frame_format import encode_frame, encode_header
from app.device.synthetic import (
    EverydayAction,
    Placement,
    SensorNoise,
    SyntheticPerson,
    VirtualOperator,
)
from app.evaluation.negatives import evaluate_negatives, recording_seconds
from app.pipeline.skeleton import Frame

runner = CliRunner()


def _write_actions(path: Path, kinds: tuple[str, ...]) -> int:
    """A recording of one person doing everyday actions back to back (6 s each)."""
    operator = VirtualOperator(
        SyntheticPerson(body_id="1", placement=Placement(z_m=2.0)), noise=SensorNoise(), seed=1
    )
    frames: list[Frame] = []
    t = 0.0
    for kind in kinds:
        action = EverydayAction(kind)  # type: ignore[arg-type]
        frames += operator.render(action, t)
        t = operator.next_t(t, action.duration_s)
    path.write_text(
        "\n".join([encode_header(), *(encode_frame(f) for f in frames)]) + "\n", encoding="utf-8"
    )
    return len(frames)


def test_recording_seconds_counts_one_period_per_frame() -> None:
    frames = [Frame(k / 30.0, ()) for k in range(31)]
    assert recording_seconds(frames) == pytest.approx(31 / 30.0)
    assert recording_seconds(frames[:1]) == 0.0
    assert recording_seconds([]) == 0.0


def test_everyday_actions_fire_the_paper_criterion_but_not_the_robust_preset(
    tmp_path: Path,
) -> None:
    path = tmp_path / "actions.jsonl"
    frames = _write_actions(path, ("clapping", "reading", "waving"))
    result = evaluate_negatives([path])
    entry = result["files"]["actions.jsonl"]
    assert entry["frames"] == frames == result["frames"]
    assert entry["seconds"] == pytest.approx(18.0, abs=0.1)
    assert entry["robust"] == {"events": 0, "per_minute": 0.0, "at_s": [], "arms": []}
    # The paper's criterion alone (hand at shoulder height for 1 s) takes each action for one.
    assert entry["paper"]["events"] == 3
    assert entry["paper"]["per_minute"] == pytest.approx(3 / entry["seconds"] * 60, abs=1e-3)
    assert [int(t // 6) for t in entry["paper"]["at_s"]] == [0, 1, 2]
    assert result["presets"]["paper"]["events"] == 3


def test_ntu_samples_give_no_robust_false_positives(ntu_files: list[Path]) -> None:
    result = evaluate_negatives(ntu_files)
    assert set(result["files"]) == {p.name for p in ntu_files}
    assert result["presets"]["robust"]["events"] == 0
    seconds = sum(e["seconds"] for e in result["files"].values())
    assert result["seconds"] == pytest.approx(seconds, abs=1e-2)
    paper = result["presets"]["paper"]
    assert paper["per_minute"] == pytest.approx(paper["events"] / result["seconds"] * 60, abs=1e-2)


def test_cli_json_and_table(tmp_path: Path) -> None:
    path = tmp_path / "clap.jsonl"
    _write_actions(path, ("clapping",))
    result = runner.invoke(app, ["eval", "negatives", str(path), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["presets"]["robust"]["events"] == 0
    assert data["presets"]["paper"]["events"] == 1
    table = runner.invoke(app, ["eval", "negatives", str(path)])
    assert table.exit_code == 0
    assert "clap.jsonl" in table.stdout and "total" in table.stdout


def test_cli_reports_a_broken_file_clearly(tmp_path: Path) -> None:
    path = tmp_path / "broken.jsonl"
    path.write_text('{"t": 0.0, "bodies": []}\n{"t": "soon"}\n', encoding="utf-8")
    result = runner.invoke(app, ["eval", "negatives", str(path)])
    assert result.exit_code == 2
    assert "line 2" in result.output
