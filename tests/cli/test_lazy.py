"""The CLI imports a command's module only when that command runs."""

from __future__ import annotations

import inspect
import subprocess
import sys

import pytest

from app.cli import COMMANDS, load_commands, reflowed
from tests.conftest import REPO_ROOT

_PROBE = """
import sys
from typer.testing import CliRunner
from app.cli import app
result = CliRunner().invoke(app, sys.argv[1:])
assert result.exit_code == 0, result.output
print(result.output)
print("MODULES", " ".join(sorted(m for m in sys.modules if m.startswith(("app", "numpy")))))
"""


def _modules_after(*args: str) -> tuple[str, set[str]]:
    out = subprocess.run(
        [sys.executable, "-c", _PROBE, *args],
        capture_output=True,
        text=True,
        cwd=REPO_ROOT,
        check=True,
        env={"TERMINAL_WIDTH": "200", "PATH": "/usr/bin:/bin"},
    ).stdout
    help_text, _, modules = out.rpartition("MODULES ")
    return help_text, set(modules.split())


def test_root_help_lists_every_command_without_importing_one() -> None:
    help_text, modules = _modules_after("--help")
    for name, (_, line) in COMMANDS.items():
        assert f"{name}  " in help_text
        assert line in help_text
    assert not {m for m in modules if m.startswith("app.cli.") and m != "app.cli.root_help"}
    assert "numpy" not in modules
    assert "app.pipeline" not in modules


@pytest.mark.parametrize(
    ("command", "module"), [("detect", "app.cli.detect"), ("eval", "app.cli.evaluate")]
)
def test_a_command_imports_its_own_module_only(command: str, module: str) -> None:
    help_text, modules = _modules_after(command, "--help")
    assert "Usage:" in help_text and command in help_text
    cli_modules = {m for m in modules if m.startswith("app.cli.")}
    others = {mod for mod, _ in COMMANDS.values()} - {module}
    assert module in cli_modules
    assert not cli_modules & others


@pytest.mark.parametrize("name", list(COMMANDS))
def test_listed_help_is_the_commands_own_first_line(name: str) -> None:
    command = load_commands(COMMANDS[name][0])[name]
    doc = inspect.cleandoc(command.help or "").split("\n\n")[0].replace("\n", " ")
    assert doc == COMMANDS[name][1]


def test_unknown_command_suggests_the_close_name() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "app", "detec"], capture_output=True, text=True, cwd=REPO_ROOT
    )
    assert result.returncode == 2
    assert "'detect'" in result.stderr


def test_every_registered_command_is_listed() -> None:
    registered: set[str] = set()
    for module in {module for module, _ in COMMANDS.values()}:
        registered |= set(load_commands(module))
    assert registered == set(COMMANDS)


def _all_commands(command: object) -> list[object]:
    subs = getattr(command, "commands", {})
    return [command, *(c for sub in subs.values() for c in _all_commands(sub))]


@pytest.mark.parametrize("module", sorted({module for module, _ in COMMANDS.values()}))
def test_command_help_is_one_line_per_paragraph_without_code_marks(module: str) -> None:
    # typer's rich help keeps a docstring's single line breaks: as written, a paragraph would
    # break mid-sentence wherever the source wrapped it.
    for command in (c for top in load_commands(module).values() for c in _all_commands(top)):
        text = getattr(command, "help", None) or ""
        assert "``" not in text, command
        paragraphs = [p for p in text.split("\n\n") if not p.startswith("\b")]
        assert all("\n" not in p for p in paragraphs), command


def test_reflowing_keeps_the_lines_of_a_no_rewrap_paragraph() -> None:
    doc = "Runs it\n  twice.\n\n\b\nline one\nline two\n\nSee ``--out``\nfor the file."
    assert reflowed(doc) == "Runs it twice.\n\n\b\nline one\nline two\n\nSee --out for the file."


def test_bench_help_flows_at_the_terminals_width() -> None:
    out = subprocess.run(
        [sys.executable, "-m", "app", "bench", "--help"],
        capture_output=True,
        text=True,
        cwd=REPO_ROOT,
        env={"COLUMNS": "200", "PATH": "/usr/bin:/bin"},
        check=True,
    ).stdout
    # One wide line holds the whole second paragraph of the docstring.
    assert "to stdout. Targets that compare two figures use figures of this one run" in out
