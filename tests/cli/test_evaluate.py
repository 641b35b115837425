"""``pointbot eval``: JSON on stdout only, the compare table, plots, bad options."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from app.cli import app

runner = CliRunner()


def _json(args: list[str]) -> dict:
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_accuracy_json_is_one_object_with_every_direction() -> None:
    data = _json(["eval", "accuracy", "--trials", "1", "--seed", "5", "--json"])
    assert list(data["directions"]) == ["N", "NW", "W", "SW", "SE", "E", "NE"]
    for figures in data["directions"].values():
        assert figures["trials"] == 1
        for key in ("mean_error_deg", "median_error_deg", "std_error_deg", "mean_detection_s"):
            assert key in figures
    assert data["overall"]["trials"] == 7
    assert data["config"] == {
        "preset": "robust",
        "method": "shoulder-hand",
        "trials_per_direction": 1,
        "seed": 5,
    }
    # Reproducible: the same seed prints the same figures.
    assert _json(["eval", "accuracy", "--trials", "1", "--seed", "5", "--json"]) == data


def test_method_and_preset_options_select_the_config() -> None:
    data = _json(
        ["eval", "accuracy", "--trials", "1", "--preset", "paper", "--method", "elbow-hand",
         "--json"]
    )  # fmt: skip
    assert data["config"]["preset"] == "paper"
    assert data["config"]["method"] == "elbow-hand"


def test_compare_runs_every_method_under_both_presets_on_the_same_trials() -> None:
    data = _json(["eval", "accuracy", "--trials", "1", "--compare", "--json"])
    pairs = [(r["config"]["preset"], r["config"]["method"]) for r in data["runs"]]
    assert pairs == [
        (p, m) for p in ("robust", "paper") for m in ("shoulder-hand", "head-hand", "elbow-hand")
    ]
    # Same frames: the ray method does not change when the hold starts, so detection times of
    # one preset agree across methods.
    robust = [r["overall"]["mean_detection_s"] for r in data["runs"][:3]]
    assert len(set(robust)) == 1
    table = runner.invoke(app, ["eval", "accuracy", "--trials", "1", "--compare"])
    assert table.exit_code == 0
    assert "head-hand" in table.stdout and "paper" in table.stdout


def test_table_output_names_the_paper_figures() -> None:
    result = runner.invoke(app, ["eval", "accuracy", "--trials", "1"])
    assert result.exit_code == 0
    assert "4.69" in result.stdout  # the paper's NW mean
    assert "3.59" in result.stdout


@pytest.mark.parametrize(
    "args",
    [["--preset", "fast"], ["--method", "eye-hand"], ["--trials", "0"]],
)
def test_bad_options_are_refused(args: list[str]) -> None:
    result = runner.invoke(app, ["eval", "accuracy", *args])
    assert result.exit_code == 2


def test_plots_are_written_as_png(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    out = tmp_path / "plots"
    result = runner.invoke(
        app, ["eval", "accuracy", "--trials", "2", "--plots", str(out), "--json"]
    )
    assert result.exit_code == 0, result.output
    json.loads(result.stdout)  # the plots' messages went to stderr
    for name in ("error_by_direction.png", "detection_by_direction.png"):
        data = (out / name).read_bytes()
        assert data.startswith(b"\x89PNG") and len(data) > 5000


def test_plots_without_matplotlib_say_how_to_install_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import builtins

    real_import = builtins.__import__

    def no_matplotlib(name: str, *args: object, **kwargs: object) -> object:
        if name == "matplotlib" or name.startswith("matplotlib."):
            raise ImportError(f"No module named {name!r}")
        return real_import(name, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(builtins, "__import__", no_matplotlib)
    result = runner.invoke(app, ["eval", "accuracy", "--trials", "1", "--plots", str(tmp_path)])
    assert result.exit_code == 2
    assert "pip install 'pointbot[plots]'" in result.output
    assert not list(tmp_path.iterdir())
