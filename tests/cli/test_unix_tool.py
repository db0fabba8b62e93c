"""The command line behaves like a Unix tool: a reader that stops early (``|
head -1``) ends it quietly, and its messages name only options that exist."""

from __future__ import annotations

import argparse
import importlib
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from soundsync_tui.cli import BROKEN_PIPE, SUBCOMMANDS

ROOT = Path(__file__).resolve().parents[2]
DEMO = ROOT / "soundsync_tui" / "demo" / "frog"
COMMANDS = ROOT / "soundsync_tui" / "commands"


@pytest.fixture
def demo(tmp_path):
    root = tmp_path / "frog"
    shutil.copytree(DEMO, root)
    return root


def test_info_into_a_reader_that_went_away_exits_quietly(demo):
    # the read end is closed before the command writes: its first write fails
    proc = subprocess.Popen(
        [sys.executable, "-m", "soundsync_tui", "info", "frog.track"],
        cwd=demo,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    proc.stdout.close()
    err = proc.stderr.read()
    assert proc.wait(timeout=60) == BROKEN_PIPE == 141
    assert err == b""


def _shell(pipeline: str, cwd) -> subprocess.CompletedProcess:
    cmd = f"'{sys.executable}' -m soundsync_tui {pipeline}; echo \"status ${{PIPESTATUS[0]}}\""
    return subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, cwd=cwd, timeout=60)


def test_in_a_shell_pipe_a_reader_that_stops_early_gets_no_traceback(demo):
    # `true` exits at once, long before Python has started and written: the
    # command's write meets a closed pipe, as `| head -1` does on long output
    r = _shell("info frog.track | true", demo)
    assert r.stdout == f"status {BROKEN_PIPE}\n"
    assert r.stderr == ""
    r = _shell("info frog.track | head -1", demo)
    assert r.stdout.splitlines()[0] == "frog.track: track file"
    assert r.stdout.splitlines()[1] in ("status 0", f"status {BROKEN_PIPE}")  # a race
    assert r.stderr == ""


def test_main_in_process_returns_141_on_a_broken_pipe(monkeypatch, capsys):
    from soundsync_tui import cli

    def broken(argv):
        raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(cli, "_main", broken)
    assert cli.main(["info", "x"]) == BROKEN_PIPE
    assert capsys.readouterr().err == ""


def _options(parser: argparse.ArgumentParser) -> set[str]:
    found = set()
    for action in parser._actions:
        found.update(action.option_strings)
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                found |= _options(sub)
    return found


def _editor_options() -> set[str]:
    from soundsync_tui.loading import parser

    return _options(parser())


FLAG = re.compile(r"(?<![\w-])(--?[a-z][a-z-]*[a-z])\b")


@pytest.mark.parametrize("name", sorted(SUBCOMMANDS))
def test_every_option_a_command_names_exists(name):
    """Each ``--option`` (or ``-option``) in a command's source -- its messages,
    help and docstring -- is one of its own options."""
    module_name = SUBCOMMANDS[name][0]
    module = importlib.import_module(f"soundsync_tui.commands.{module_name}")
    parser = argparse.ArgumentParser(prog=name)
    module.add_arguments(parser)
    options = _options(parser)
    if module_name == "demo":
        options |= _editor_options()  # it opens the editor
    source = (COMMANDS / f"{module_name}.py").read_text()
    named = {m for m in FLAG.findall(source) if m not in ("-h",)}
    named -= {"--help"}
    missing = sorted(flag for flag in named if flag not in options)
    assert missing == [], f"{name} names options it does not have: {missing}"


def test_messages_shared_by_the_commands_name_only_options_they_have():
    # _files.py serves the commands that edit a track: each of them has --force
    for name in ("event", "mark", "shift", "fps", "fmt", "import", "export"):
        module = importlib.import_module(f"soundsync_tui.commands.{SUBCOMMANDS[name][0]}")
        parser = argparse.ArgumentParser(prog=name)
        module.add_arguments(parser)
        assert "--force" in _options(parser), name


def test_a_read_only_track_names_force_and_not_the_editors_button(tmp_path):
    track = tmp_path / "t.track"
    track.write_text("fps 24\nbegin keytrack a\n\tevent 1 k flat 1.0\nend\n")
    track.chmod(0o444)
    try:
        r = subprocess.run(
            [sys.executable, "-m", "soundsync_tui", "shift", str(track), "2"],
            capture_output=True,
            text=True,
            timeout=60,
        )
    finally:
        track.chmod(0o644)
    assert r.returncode == 1
    assert r.stderr.rstrip().endswith("; --force to replace it"), r.stderr
    assert "save anyway" not in r.stderr
