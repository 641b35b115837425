"""Targets against figures: ratios within one run, met or not; absent benchmarks left out."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from app.bench.goals import GOALS, check_goals, figure, ratio
from app.cli.bench import results_table
from tests.conftest import REPO_ROOT

RESULTS = {
    "recognizer": {
        "bodies_1": {"frames_per_s": 30_000.0, "p99_us": 80.0},
        "bodies_6": {"frames_per_s": 9_000.0, "p99_us": 400.0},
    },
    "replay": {"frames_per_s": 12_000.0},
    "scene": {
        "cpu_share": 0.09,
        "server_cpu_share_no_client": 0.066,
        "server_cpu_share_without_scene": 0.06,
    },
}


def test_figures_and_ratios_are_read_by_path() -> None:
    assert figure(RESULTS, "recognizer.bodies_1.p99_us") == 80.0
    assert figure(RESULTS, "recognizer.bodies_9.p99_us") is None
    assert ratio(RESULTS, "replay.frames_per_s", "recognizer.bodies_1.frames_per_s") == 0.4
    assert ratio(RESULTS, "replay.frames_per_s", "scene.missing") is None


def test_goals_are_checked_against_their_limits() -> None:
    goals = check_goals(RESULTS)
    assert goals["recognizer.bodies_6 / bodies_1 frames_per_s"] == {
        "value": 0.3,
        "target": ">= 0.33",
        "met": False,
    }
    assert goals["replay.frames_per_s / recognizer.bodies_1.frames_per_s"]["met"] is False
    no_client = goals["scene.server_cpu_share_no_client / server_cpu_share_without_scene"]
    assert no_client["value"] == pytest.approx(1.1) and no_client["met"] is True
    assert goals["recognizer.bodies_1.p99_us"]["met"] is True
    # Benchmarks that did not run have no goals; a figure missing from a run that did is "?".
    assert "ingest_latency.p99_ms" not in goals and "cli.help_over_import" not in goals
    assert check_goals({"cli": {}})["cli.help_over_import"]["met"] is None
    assert {g.benchmark for g in GOALS} >= {"recognizer", "replay", "scene", "cli", "memory"}


def test_the_table_shows_each_figure_with_its_target_and_verdict() -> None:
    from rich.console import Console

    results = {**RESULTS, "goals": check_goals(RESULTS)}
    console = Console(width=160, record=True, color_system=None)
    console.print(results_table(["recognizer", "replay", "scene"], results))
    text = console.export_text()
    p99 = next(line for line in text.splitlines() if "bodies_1.p99_us" in line)
    assert "80" in p99 and "< 200" in p99 and "met" in p99
    six = next(line for line in text.splitlines() if "bodies_6 / bodies_1" in line)
    assert "0.3" in six and ">= 0.33" in six and "not met" in six


def test_bench_command_prints_progress_on_stderr_and_json_with_goals_on_stdout() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "app", "bench", "--only", "cli", "--json"],
        capture_output=True,
        text=True,
        cwd=REPO_ROOT,
        check=True,
    )
    result = json.loads(done.stdout)
    assert set(result) == {"cli", "goals", "machine"}
    assert result["cli"]["help_over_import"] == pytest.approx(
        result["cli"]["help_s"] / result["cli"]["import_typer_rich_s"], rel=0.01
    )
    assert result["goals"]["cli.help_over_import"]["target"] == "<= 1.8"
    assert result["machine"]["cpus_usable"] >= 1
    assert "bench cli: done in" in done.stderr
