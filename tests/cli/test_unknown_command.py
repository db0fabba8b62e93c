"""A first word that is neither a command nor a file is refused with the
command meant (before, ``soundsync-tui format x.track`` was taken as the editor
opening "format", and argparse complained about ``x.track``)."""

from __future__ import annotations

import pytest

from soundsync_tui.cli import main, unknown_command


@pytest.mark.parametrize(
    ("argv", "meant"),
    [
        (["format", "shot.track"], "'fmt'"),
        (["convert", "a.pgo", "b.track"], "'import or export'"),
        (["chek", "shot.track"], "'check'"),
        (["recognise", "a.wav"], "'recognize'"),
    ],
)
def test_a_wrong_command_names_the_one_meant(argv, meant, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert f"'{argv[0]}' is neither a command nor a file" in err
    assert f"did you mean {meant}?" in err


def test_a_word_like_nothing_gets_the_command_list_hint(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["zzqx"]) == 2
    err = capsys.readouterr().err
    assert "did you mean" not in err and "'soundsync-tui help' lists the commands" in err


def test_files_options_and_paths_still_go_to_the_editor(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "format").write_text("")  # a file of that name is opened, not refused
    for argv in (["format"], ["shot.track"], ["--ascii"], ["./check"], []):
        assert unknown_command(argv) is None, argv
