"""The commands and the editor tell keyset from track files by one rule
(``model.validate.looks_like_keyset``), so they agree on every file, ambiguous ones
included."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from soundsync_tui.commands._files import FileProblem, kind_of, read_any, read_track_file
from soundsync_tui.loading import sniff
from soundsync_tui.model.keyset import KeysetFile
from soundsync_tui.model.track import TrackFile

FILES = {
    "head.keyset": b"wire w 0\n\nbegin keyset head\n    key open 0 open.png\nend\n",
    "frog.track": b"fps 24\n\nbegin keytrack head\n    event 0 open flat 1.0\nend\n",
    # ambiguous: a keyset word and a track block; the old command rule called it a
    # track (a tie, decided by the name), the editor a keyset
    "both.track": b"wire w 0\n\nbegin keytrack head\n    event 0 open flat 1.0\nend\n",
    # ambiguous: nothing of either kind; the old command rule went by the name
    "empty.keyset": b"",
    "comment.ks": b"# nothing here yet\n",
}
EXPECTED = {
    "head.keyset": "keyset",
    "frog.track": "track",
    "both.track": "keyset",
    "empty.keyset": "track",
    "comment.ks": "track",
}


@pytest.mark.parametrize("name", sorted(FILES))
def test_commands_and_editor_agree(tmp_path, name):
    path = tmp_path / name
    path.write_bytes(FILES[name])
    editor = sniff(path)
    assert editor == EXPECTED[name]
    assert kind_of(FILES[name]) == editor
    file = read_any(path)
    assert isinstance(file, KeysetFile if editor == "keyset" else TrackFile)
    if editor == "keyset":
        with pytest.raises(FileProblem, match="is a keyset file"):
            read_track_file(path)
    else:
        assert isinstance(read_track_file(path), TrackFile)


def test_info_command_reads_an_ambiguous_file_as_the_editor_does(tmp_path):
    path = tmp_path / "both.track"
    path.write_bytes(FILES["both.track"])
    r = subprocess.run(
        [sys.executable, "-m", "soundsync_tui", "info", str(path)],
        capture_output=True,
        text=True,
        env=dict(os.environ),
        timeout=60,
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(f"{path}: keyset file")
    assert sniff(path) == "keyset"
