"""The command line as a new user meets it: every --help, and every error naming what and how."""

from __future__ import annotations

import socket
import subprocess
import sys
from pathlib import Path
from typing import Any

import click
import pytest
import typer
from rich.console import Console
from typer.testing import CliRunner

from app.cli import app
from app.cli.sim import _table
from app.cli.tables import compact
from app.evaluation.negatives import evaluate_negatives
from app.evaluation.report import negatives_table

runner = CliRunner(env={"COLUMNS": "300", "NO_COLOR": "1", "TERM": "dumb"})
REPO = Path(__file__).resolve().parents[2]


def _command_paths(command: Any, prefix: tuple[str, ...] = ()) -> list[tuple[str, ...]]:
    paths = [prefix]
    if hasattr(command, "list_commands"):  # a group (typer may bundle its own click)
        context = type(click.Context(command))(command)
        for name in command.list_commands(context):
            _, sub, _ = command.resolve_command(context, [name])  # loads a lazy command
            assert sub is not None
            paths += _command_paths(sub, (*prefix, name))
    return paths


COMMANDS = _command_paths(typer.main.get_command(app))


def test_every_command_is_covered() -> None:
    names = {" ".join(p) for p in COMMANDS}
    assert {"detect", "record", "convert", "send", "sim", "serve", "bench", "eval accuracy",
            "eval negatives"} <= names  # fmt: skip


@pytest.mark.parametrize("path", COMMANDS, ids=lambda p: " ".join(p) or "pointbot")
def test_help_of_every_command_runs(path: tuple[str, ...]) -> None:
    result = runner.invoke(app, [*path, "--help"])
    assert result.exit_code == 0, result.output
    assert "Usage:" in result.output and result.exception is None


def test_send_help_shows_the_url_forms() -> None:
    # rich used to read "[/api/frames]" in the --url help as a closing markup tag and crash.
    result = subprocess.run(
        [sys.executable, "-m", "app", "send", "--help"],
        capture_output=True, text=True, timeout=60, cwd=REPO, env={"COLUMNS": "200", "PATH": ""},
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert "ws://HOST:PORT" in result.stdout and "/api/frames" in result.stdout


def _detect(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "app", "detect", *args],
        capture_output=True, text=True, timeout=60, cwd=REPO,
    )  # fmt: skip


def test_detect_missing_file_names_it_and_prints_no_table(tmp_path: Path) -> None:
    missing = tmp_path / "nope.jsonl"
    result = _detect(str(missing))
    assert result.returncode == 2
    assert f"error: {missing}: no such file; check the path" in result.stderr
    assert "Errno" not in result.stderr
    assert "frames" not in result.stderr and "pointbot detect (preset" not in result.stderr


def test_detect_binary_file_names_it(tmp_path: Path) -> None:
    binary = tmp_path / "photo.jsonl"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xd0\xff")
    result = _detect(str(binary))
    assert result.returncode == 2
    assert f"{binary}: not a text recording (byte 0x89 is not UTF-8)" in result.stderr
    expected = "pointbot JSONL frames, an MCAP recording or an NTU RGB+D .skeleton file"
    assert expected in result.stderr
    assert "pointbot detect (preset" not in result.stderr


def test_detect_message_quoting_json_is_printed_whole(tmp_path: Path) -> None:
    # "[x, y, z]" in a message is text, not rich markup: no "must be  numbers".
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"t": 0.0, "bodies": [{"id": "1", "joints": {"Head": [1, 2]}}]}\n')
    result = _detect(str(bad))
    assert result.returncode == 2
    assert "joint 'Head' must be [x, y, z] numbers, got [1, 2]" in result.stderr
    assert "must be  numbers" not in result.stderr


def test_detect_does_not_cut_file_names(tmp_path: Path) -> None:
    long_name = tmp_path / "S001C001P001R001A011_with_a_long_name.jsonl"
    long_name.write_text('{"t": 0.0, "bodies": []}\n{"t": 0.1, "bodies": []}\n')
    result = subprocess.run(
        [sys.executable, "-m", "app", "detect", str(long_name)],
        capture_output=True, text=True, timeout=60, cwd=REPO, env={"COLUMNS": "80", "PATH": ""},
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert long_name.name in result.stderr and "…" not in result.stderr


def test_misspelt_setting_suggests_the_right_one(tmp_path: Path) -> None:
    result = runner.invoke(app, ["detect", str(tmp_path / "x.jsonl"), "--set", "detection.hold=1"])
    assert result.exit_code == 2
    assert "detection.hold: no such setting; did you mean detection.hold_s?" in result.output
    section = runner.invoke(app, ["sim", "--set", "detecton.hold_s=1"])
    assert "did you mean detection.hold_s?" in section.output and section.exit_code == 2
    bare = runner.invoke(app, ["sim", "--set", "v_max=3"])
    assert "did you mean speed.v_max?" in bare.output and bare.exit_code == 2


def _dead_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]  # closed again: nothing listens there


@pytest.mark.parametrize("scheme, path", [("ws", "/ws/frames"), ("http", "/api/frames")])
def test_send_to_a_dead_port_names_the_url(tmp_path: Path, scheme: str, path: str) -> None:
    recording = tmp_path / "one.jsonl"
    recording.write_text('{"t": 0.0, "bodies": []}\n')
    url = f"{scheme}://127.0.0.1:{_dead_port()}"
    result = runner.invoke(app, ["send", str(recording), "--url", url, "--fast"])
    assert result.exit_code == 2
    assert f"error: {url}{path}: connection refused (no server listening there)" in result.output
    assert "fix: start the server first" in result.output and "Errno" not in result.output


def test_send_missing_file_is_named_before_connecting(tmp_path: Path) -> None:
    missing = tmp_path / "gone.jsonl"
    result = runner.invoke(app, ["send", str(missing), "--url", f"ws://127.0.0.1:{_dead_port()}"])
    assert result.exit_code == 2
    assert f"error: {missing}: no such file" in result.output
    assert "connection refused" not in result.output


def test_serve_replay_of_a_missing_file_names_it(tmp_path: Path) -> None:
    missing = tmp_path / "gone.jsonl"
    result = subprocess.run(
        [sys.executable, "-m", "app", "serve", "--source", f"replay:{missing}",
         "--port", "0", "--viser-port", "0"],
        capture_output=True, text=True, timeout=60, cwd=tmp_path,
        env={"PYTHONPATH": str(REPO), "PATH": ""},
    )  # fmt: skip
    assert result.returncode == 2
    assert f"error: --source replay:{missing}: no such file" in result.stderr
    assert "cannot serve" not in result.stderr


def _lines_at_80(table) -> list[str]:
    console = Console(width=80, record=True, file=open("/dev/null", "w"))  # noqa: SIM115
    console.print(table)
    return console.export_text().splitlines()


def test_sim_table_fits_80_columns_with_whole_headers() -> None:
    mean = {"completion_time_s": 65.5, "gestures": 11.0, "wall_hits": 0.0, "success": 1.0,
            "path_length": 184.07, "avg_speed": 2.81}  # fmt: skip
    result = {"trials": [{"trial": 0, **mean, "success": True}], "mean": mean}
    lines = _lines_at_80(_table(result, "feedback", "hotel-hallway", 0))
    assert max(len(line) for line in lines) <= 80
    header = next(line for line in lines if "trial" in line)
    for word in ("time s", "gestures", "wall hits", "success", "path px", "speed px/s"):
        assert word in header


def test_eval_negatives_table_fits_80_columns_without_cutting_names(tmp_path: Path) -> None:
    recording = tmp_path / "S001C001P001R001A011.skeleton.jsonl"
    recording.write_text("".join(f'{{"t": {k / 30}, "bodies": []}}\n' for k in range(90)))
    table = negatives_table(evaluate_negatives([recording]))
    lines = _lines_at_80(compact(table, 80))
    assert max(len(line) for line in lines) <= 80
    assert any(recording.name in line for line in lines) and "…" not in "".join(lines)
    header_words = {w for line in lines[:4] for w in line.split()}
    assert {"file", "seconds", "robust", "paper", "events", "/min"} <= header_words
