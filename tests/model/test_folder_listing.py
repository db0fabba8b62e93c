"""The file picker's pure half (``model.folder_listing``): what Tab completes,
what each entry reads as, and that names are shown through the one sanitiser."""

from __future__ import annotations

import os
import subprocess
import sys

from soundsync_tui.model.folder_listing import (
    Completion,
    Entry,
    complete,
    resolve,
    safe_prefix,
    shown_path,
    what_is,
)

TRACK = b"fps 24\nbegin keytrack head\n    event 0 open flat 1.0\nend\n"


def _folder(tmp_path):
    (tmp_path / "scenes").mkdir()
    (tmp_path / "scenes" / "one.track").write_bytes(TRACK)
    (tmp_path / "scene-notes.txt").write_text("x")
    (tmp_path / ".hidden.track").write_bytes(TRACK)
    (tmp_path / "frog.track").write_bytes(TRACK)
    (tmp_path / "frog.keyset").write_bytes(b"wire w 0\n")
    return tmp_path


def test_tab_completes_as_far_as_the_names_agree(tmp_path):
    folder = _folder(tmp_path)
    assert complete("scenes", folder) == Completion("scenes/")  # a lone folder gets its /
    assert complete("scenes/o", folder) == Completion("scenes/one.track")
    many = complete("f", folder)
    assert many.value == "frog."
    assert many.status == "2 match: frog.keyset, frog.track"
    assert complete("zz", folder) == Completion(None, "nothing starts with that")
    # dot names only when the typed part starts with a dot
    assert complete("", folder).status.startswith("4 match: frog.keyset, frog.track, scene")
    assert complete(".h", folder) == Completion(".hidden.track")
    # an absolute path and one from another folder
    assert complete(f"{folder}/scenes/o", folder / "scenes").value == f"{folder}/scenes/one.track"
    assert complete("../fr", folder / "scenes").value == "../frog."


def test_a_name_with_a_control_character_is_highlighted_not_typed(tmp_path):
    (tmp_path / "b]\x1b[31m.track").write_bytes(TRACK)
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "c\x07.track").write_bytes(TRACK)
    done = complete("b", tmp_path)
    assert done == Completion(
        "", "that name has control characters: pick it in the list", "b]\x1b[31m.track"
    )
    # in another folder than the one listed: the safe part only, nothing highlighted
    done = complete("sub/c", tmp_path)
    assert (done.value, done.highlight) == ("sub/c", None)
    assert "control characters" in done.status


def test_many_matches_are_listed_shown_and_counted(tmp_path):
    for i in range(10):
        (tmp_path / f"take\x1b{i}.track").write_bytes(TRACK)
    done = complete("ta", tmp_path)
    assert done.value == "take"  # the common part up to the escape
    assert done.status.startswith("10 match: take\\x1b0.track, take\\x1b1.track")
    assert done.status.endswith(" and 2 more")
    assert done.status.isprintable()


def test_an_unreadable_folder_is_named(tmp_path):
    done = complete("gone\x1b/x", tmp_path)
    assert done.value is None
    assert done.status.startswith(f"cannot read {tmp_path}/gone\\x1b: ")


def test_what_each_entry_reads_as(tmp_path):
    (tmp_path / "a.track").write_bytes(TRACK)
    (tmp_path / "k.track").write_bytes(b"wire w 0\nbegin keyset head\nend\n")
    (tmp_path / "w.track").write_bytes(TRACK.decode().encode("utf-16"))
    (tmp_path / "n.track").write_bytes(bytes(range(256)))
    (tmp_path / "s.keyset").write_bytes(b"RIFF\x24\x00\x00\x00WAVEfmt " + bytes(40))
    os.mkfifo(tmp_path / "p.track")
    assert what_is(tmp_path / "a.track") == "track"
    assert what_is(tmp_path / "k.track") == "keyset"
    assert what_is(tmp_path / "w.track") == "UTF-16 text"
    assert what_is(tmp_path / "n.track") == "binary"
    assert what_is(tmp_path / "s.keyset") == "sound"
    assert what_is(tmp_path / "p.track") == "not a file"
    assert what_is(tmp_path / "gone.track") == "unreadable"


def test_names_and_paths_are_shown_escaped(tmp_path, monkeypatch):
    assert Entry("a\x1b]2;X\x07.track", "track").label == "a\\x1b]2;X\\x07.track"
    assert Entry("dir\u202e", "folder").label == "dir\\u202e/"
    assert Entry("nb\u00a0sp", "track").label == "nb\\xa0sp"
    assert safe_prefix("ab\x1bc") == "ab"
    assert safe_prefix("ab\u00a0c") == "ab"
    monkeypatch.setenv("HOME", str(tmp_path))
    assert shown_path(tmp_path / "x\x9by") == "~/x\\x9by"
    assert shown_path(tmp_path) == "~"
    assert resolve(tmp_path, "a/../b") == tmp_path / "b"


def test_the_listing_imports_no_textual():
    code = (
        "import sys, soundsync_tui.model.folder_listing\n"
        "assert not any(m.split('.')[0] in ('textual', 'rich') for m in sys.modules), 'ui'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)
