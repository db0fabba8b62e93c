"""SIGKILL at random moments of a stream of saves (a second process saving two
texts of 256 KiB in turn, killed after a random delay): every time the file is
one of the two texts, whole, and the next clean-up leaves no temporary.  For a
hard-linked file (saved in place after a backup) a kill during the overwrite
leaves the file half-written but keeps the backup, which holds the old text:
no kill loses both."""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from soundsync_tui.model.save import clean_stale_temporaries

A = b"fps 24\n" + b"# a\n" * 65536
B = b"fps 30\n" + b"# bb\n" * 52429
SAVER = """
import sys
from soundsync_tui.model.save import atomic_write
a, b = open(sys.argv[2], "rb").read(), open(sys.argv[3], "rb").read()
print("go", flush=True)
while True:
    atomic_write(sys.argv[1], a)
    atomic_write(sys.argv[1], b)
"""
KILLS = 10


def _kill_during_saves(target: Path, texts: Path, delay: float) -> None:
    proc = subprocess.Popen(
        [sys.executable, "-c", SAVER, str(target), str(texts / "a"), str(texts / "b")],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout.readline().strip() == "go"
        time.sleep(delay)
        os.kill(proc.pid, signal.SIGKILL)
        assert proc.wait(timeout=30) == -signal.SIGKILL
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.stdout.close()


@pytest.fixture
def texts(tmp_path):
    folder = tmp_path / "texts"
    folder.mkdir()
    (folder / "a").write_bytes(A)
    (folder / "b").write_bytes(B)
    return folder


def test_sigkill_mid_save_leaves_the_old_or_the_new_file(tmp_path, texts):
    rng = random.Random(10)
    folder = tmp_path / "work"
    folder.mkdir()
    target = folder / "a.track"
    target.write_bytes(A)
    for _ in range(KILLS):
        _kill_during_saves(target, texts, rng.uniform(0.0, 0.05))
        assert target.read_bytes() in (A, B)
        assert clean_stale_temporaries(target) == []
        assert sorted(p.name for p in folder.iterdir()) == ["a.track"]


def test_sigkill_mid_in_place_save_keeps_the_text_or_its_backup(tmp_path, texts):
    rng = random.Random(11)
    folder = tmp_path / "work"
    folder.mkdir()
    target = folder / "a.track"
    target.write_bytes(A)
    os.link(target, folder / "b.track")
    for _ in range(KILLS):
        _kill_during_saves(target, texts, rng.uniform(0.0, 0.05))
        now = target.read_bytes()
        assert (folder / "b.track").read_bytes() == now  # still one file
        kept = clean_stale_temporaries(target)
        if now not in (A, B):  # killed while overwriting: the backup holds the old text
            assert len(kept) == 1 and kept[0].read_bytes() in (A, B)
            target.write_bytes(kept[0].read_bytes())  # what a person restores
            kept[0].unlink()
        else:  # whole; a backup may be left when the kill fell between the
            # overwrite and its removal: it holds the other text, and is kept
            assert kept == [] or (len(kept) == 1 and kept[0].read_bytes() in (A, B))
            for k in kept:
                k.unlink()
        assert sorted(p.name for p in folder.iterdir()) == ["a.track", "b.track"]


def test_an_unfinished_backup_is_removed_a_finished_one_kept(tmp_path):
    """Found by the in-place kills above: a save killed while writing its backup
    left an empty or partial ``.bak`` that was kept for ever (and reported as
    holding the old text), though the file itself was never touched."""
    target = tmp_path / "a.track"
    target.write_bytes(A)
    dead = 999999999
    empty = tmp_path / f".a.track.{dead}.aaaaaaaa.bak"
    empty.write_bytes(b"")
    partial = tmp_path / f".a.track.{dead}.bbbbbbbb.bak"
    partial.write_bytes(A[:1000])
    finished = tmp_path / f".a.track.{dead}.cccccccc.bak"  # the overwrite died after it
    finished.write_bytes(A[:1000])
    os.chmod(finished, 0o400)
    other = tmp_path / f".a.track.{dead}.dddddddd.bak"  # not the file's start: kept
    other.write_bytes(B[:1000])
    assert sorted(clean_stale_temporaries(target)) == sorted([finished, other])
    assert not empty.exists() and not partial.exists()
