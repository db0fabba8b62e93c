"""A track file whose comments mention ``begin keyset`` is a track for the
commands as for the editor (``model.validate.looks_like_keyset`` skips comments)."""

from __future__ import annotations

import os
import subprocess
import sys

from soundsync_tui.loading import sniff

TRACK = (
    b"# begin keyset mouth  (the keyset this track was first made for)\r\n"
    b"fps 24\r\n"
    b"\r\n"
    b"begin keytrack head\r\n"
    b"    event 0 open flat 1.0\r\n"
    b"    event 12 closed linear 1.0\r\n"
    b"end\r\n"
)
KEYSET = b"wire w 0\n\nbegin keyset head\n    key open 0 open.png\n    key closed 10 c.png\nend\n"


def _info(path):
    return subprocess.run(
        [sys.executable, "-m", "soundsync_tui", "info", str(path)],
        capture_output=True,
        text=True,
        env=dict(os.environ),
        timeout=60,
    )


def test_info_reports_a_commented_track_as_a_track(tmp_path):
    (tmp_path / "frog.keyset").write_bytes(KEYSET)
    path = tmp_path / "frog.track"
    path.write_bytes(TRACK)
    r = _info(path)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == f"{path}: track file"
    assert f"keyset file {tmp_path / 'frog.keyset'}" in lines
    assert sniff(path) == "track"


def test_info_reports_a_keyset_after_comments_as_a_keyset(tmp_path):
    path = tmp_path / "frog.ks"
    path.write_bytes(b"# keysets of the frog\n# begin keytrack head\n" + KEYSET)
    r = _info(path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(f"{path}: keyset file\nwire w, neutral frame 0\n")
    assert "keyset head: 2 keys" in r.stdout
    assert sniff(path) == "keyset"
