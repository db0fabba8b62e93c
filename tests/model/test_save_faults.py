"""Saves under real faults keep the old file whole and the edits in memory:
a full disk (a real 64 KiB tmpfs, else a file-size limit), ``ulimit -f``
(RLIMIT_FSIZE in a second process), a read-only file system (the tmpfs
remounted read-only: EROFS even for root) and a read-only folder (a second
process as uid 1000).  Each gives a clear message and leaves no temporary."""

from __future__ import annotations

import errno
import os
import resource
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from soundsync_tui.cli import main
from soundsync_tui.model import InsertEvent, load_track, parse_track
from soundsync_tui.model.save import SaveRefused, atomic_write, save

PAGE = 4096
USER = 1000


def _track(n_events: int) -> bytes:
    lines = ["sound a.wav", "fps 24", "", "begin keytrack head"]
    lines += [f"\tevent {2 * i + 1} closed flat 1.0" for i in range(n_events)]
    return ("\n".join(lines + ["end", ""])).encode()


BIG = _track(700)  # about 19 KB: five pages


def _names(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def _mount(point: Path, options: str) -> bool:
    r = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(point)],
        capture_output=True,
        text=True,
    )
    return r.returncode == 0


@pytest.fixture
def tiny_fs(tmp_path):
    """A real 64 KiB file system (tmpfs), or None where mounting is refused."""
    point = tmp_path / "fs"
    point.mkdir()
    if os.geteuid() != 0 or not _mount(point, "size=64k,mode=0755"):
        if os.environ.get("CI") and os.geteuid() == 0:
            print("tmpfs mount refused: the disk-full tests use RLIMIT_FSIZE instead")
        yield None
        return
    try:
        yield point
    finally:
        subprocess.run(["umount", "-l", str(point)], capture_output=True)


def _fill(folder: Path, leave: int) -> Path:
    """Fill the file system, then free ``leave`` bytes (whole pages)."""
    filler = folder / "filler"
    with open(filler, "ab", buffering=0) as fh:
        try:
            while fh.write(b"\0" * PAGE):
                pass
        except OSError as exc:
            assert exc.errno == errno.ENOSPC
    size = filler.stat().st_size
    os.truncate(filler, max(0, size - leave))
    st = os.statvfs(folder)
    assert abs(st.f_bavail * st.f_frsize - leave) <= PAGE, "tmpfs accounting is not as expected"
    return filler


def _limited(limit: int):
    def preexec():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    return preexec


def _cli(*args, limit: int | None = None):
    return subprocess.run(
        [sys.executable, "-m", "soundsync_tui", *map(str, args)],
        capture_output=True,
        text=True,
        timeout=60,
        preexec_fn=_limited(limit) if limit else None,
    )


# -- disk full ------------------------------------------------------------------
def test_disk_full_keeps_the_old_file_and_the_edit(tiny_fs, tmp_path):
    if tiny_fs is None:  # fallback: a file-size limit stands for the full disk
        folder = tmp_path / "limited"
        folder.mkdir()
        (folder / "a.track").write_bytes(BIG)
        r = _cli("event", "add", folder / "a.track", "head", "2", "open", limit=8 * PAGE // 2)
        assert r.returncode == 1 and "cannot be written (File too large)" in r.stderr
        assert (folder / "a.track").read_bytes() == BIG and _names(folder) == ["a.track"]
        return
    target = tiny_fs / "a.track"
    target.write_bytes(BIG)
    filler = _fill(tiny_fs, 2 * PAGE)
    tf = load_track(target)
    InsertEvent(tf, "head", 2, "open").apply()
    with pytest.raises(OSError) as info:
        save(tf)
    assert info.value.errno == errno.ENOSPC
    assert target.read_bytes() == BIG  # the old file, whole
    assert _names(tiny_fs) == ["a.track", "filler"]  # no temporary left behind
    # the edit is still in memory: once there is room, the same save lands it
    filler.unlink()
    save(tf)
    assert parse_track(target.read_bytes()).keytrack("head").event_at(2).key == "open"


def test_disk_full_from_the_command_line_says_so(tiny_fs):
    if tiny_fs is None:
        pytest.skip("covered by the RLIMIT_FSIZE fallback of the test above (no tmpfs here)")
    target = tiny_fs / "a.track"
    target.write_bytes(BIG)
    _fill(tiny_fs, PAGE)
    r = _cli("event", "add", target, "head", "2", "open")
    assert r.returncode == 1
    assert r.stderr.strip() == (
        f"soundsync-tui event add: error: {target}: cannot be written (No space left on device)"
    )
    assert target.read_bytes() == BIG and _names(tiny_fs) == ["a.track", "filler"]


def test_disk_full_during_an_in_place_save_restores_the_old_bytes(tiny_fs):
    """A hard-linked file is written in place after a backup: with room for the
    backup but not for the longer text, the overwrite fails half-way and the
    old bytes are written back."""
    if tiny_fs is None:
        pytest.skip("needs a real full disk (tmpfs): a file-size limit would stop the backup")
    target = tiny_fs / "a.track"
    target.write_bytes(BIG)
    os.link(target, tiny_fs / "b.track")
    _fill(tiny_fs, 6 * PAGE)  # the backup takes five pages; the new text needs seven
    longer = BIG + b"# " + b"x" * (2 * PAGE) + b"\n"
    with pytest.raises(OSError) as info:
        atomic_write(target, longer)
    assert info.value.errno == errno.ENOSPC
    assert target.read_bytes() == BIG == (tiny_fs / "b.track").read_bytes()
    assert _names(tiny_fs) == ["a.track", "b.track", "filler"]  # the backup is gone
    with pytest.raises(OSError):  # no room even for the backup
        _fill(tiny_fs, 0)
        atomic_write(target, longer)
    assert target.read_bytes() == BIG
    assert _names(tiny_fs) == ["a.track", "b.track", "filler"]


# -- ulimit -f ---------------------------------------------------------------------
def test_ulimit_f_refuses_the_save_and_keeps_the_file(tmp_path):
    target = tmp_path / "a.track"
    target.write_bytes(BIG)
    r = _cli("event", "add", target, "head", "2", "open", limit=4 * PAGE)  # under 19 KB
    assert r.returncode == 1
    assert r.stderr.strip() == (
        f"soundsync-tui event add: error: {target}: cannot be written (File too large)"
    )
    assert target.read_bytes() == BIG and _names(tmp_path) == ["a.track"]
    spaced = BIG.replace(b"\t", b"  ")  # fmt has something to write
    target.write_bytes(spaced)
    r = _cli("fmt", "--write", target, limit=4 * PAGE)
    assert r.returncode == 1 and "File too large" in r.stderr, r
    assert target.read_bytes() == spaced and _names(tmp_path) == ["a.track"]
    # within the limit the same command saves
    r = _cli("event", "add", target, "head", "2", "open", limit=16 * PAGE)
    assert r.returncode == 0, r.stderr
    assert parse_track(target.read_bytes()).keytrack("head").event_at(2).key == "open"


# -- read-only file system and folder ----------------------------------------------
def test_a_read_only_file_system_refuses_even_root(tiny_fs, capsys):
    if tiny_fs is None:
        pytest.skip("needs a tmpfs to remount read-only")
    target = tiny_fs / "a.track"
    target.write_bytes(BIG)
    r = subprocess.run(["mount", "-o", "remount,ro", str(tiny_fs)], capture_output=True)
    assert r.returncode == 0, r.stderr
    tf = load_track(target)
    InsertEvent(tf, "head", 2, "open").apply()
    with pytest.raises(SaveRefused, match="not writable by you"):
        save(tf)
    with pytest.raises(OSError) as info:
        save(tf, force=True)
    assert info.value.errno == errno.EROFS
    assert main(["event", "add", str(target), "head", "2", "open", "--force"]) == 1
    assert "cannot be written (Read-only file system)" in capsys.readouterr().err
    assert target.read_bytes() == BIG and _names(tiny_fs) == ["a.track"]


@pytest.mark.skipif(os.geteuid() != 0, reason="becoming uid 1000 needs root")
def test_a_read_only_folder_refuses_a_user_and_keeps_the_file():
    folder = Path(tempfile.mkdtemp(prefix="fuzz-rofolder-", dir="/tmp"))
    try:
        target = folder / "a.track"
        target.write_bytes(BIG)
        os.chown(folder, USER, USER)
        os.chown(target, USER, USER)
        os.chmod(target, 0o644)  # the user's own, writable file ...
        os.chmod(folder, 0o555)  # ... in a folder the user may not write
        err = folder.parent / f"{folder.name}.err"
        pid = os.fork()
        if pid == 0:  # the second process: uid 1000 running the command
            code = 70
            try:
                fd = os.open(err, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666)
                os.setgroups([])
                os.setgid(USER)
                os.setuid(USER)
                sys.stderr = os.fdopen(fd, "w")
                code = main(["event", "add", str(target), "head", "2", "open"])
                sys.stderr.flush()
            finally:
                os._exit(code)
        _, status = os.waitpid(pid, 0)
        message = err.read_text()
        err.unlink()
        assert os.waitstatus_to_exitcode(status) == 1
        assert message.strip() == (
            f"soundsync-tui event add: error: {target}: cannot be written (Permission denied)"
        )
        assert target.read_bytes() == BIG and _names(folder) == ["a.track"]
    finally:
        os.chmod(folder, 0o755)
        shutil.rmtree(folder, ignore_errors=True)
