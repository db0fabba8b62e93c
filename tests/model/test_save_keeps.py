"""Saves keep what the file was (owner, group, mode, extended attributes and
ACLs, hard links), refuse files that are read-only or not the user's to write
unless forced, and clean up the temporaries of saves that were killed.  Done
for real: as root, in a second process as uid 1000, with a real SIGKILL."""

import importlib
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from soundsync_tui.cli import main
from soundsync_tui.model.save import SaveRefused, atomic_write, clean_stale_temporaries

ROOT = os.geteuid() == 0
needs_root = pytest.mark.skipif(not ROOT, reason="chown to another user needs root")
USER = 1000


def temporaries(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


@pytest.fixture
def shared():
    """A folder every user may write (tmp_path's parents are root's only)."""
    folder = Path(tempfile.mkdtemp(prefix="reliab-save-", dir="/tmp"))
    os.chmod(folder, 0o777)
    yield folder
    shutil.rmtree(folder, ignore_errors=True)


def xattrs_supported(path: Path) -> bool:
    try:
        os.setxattr(path, "user.probe", b"1")
        os.removexattr(path, "user.probe")
        return True
    except OSError:
        if os.environ.get("CI"):
            pytest.fail(f"extended attributes are not supported where {path} is (CI needs them)")
        return False


@needs_root
def test_owner_group_and_mode_are_kept(tmp_path):
    target = tmp_path / "a.track"
    target.write_bytes(b"fps 24\n")
    os.chown(target, USER, USER)
    os.chmod(target, 0o640)
    atomic_write(target, b"fps 30\n")
    st = target.stat()
    assert (st.st_uid, st.st_gid, st.st_mode & 0o7777) == (USER, USER, 0o640)
    assert target.read_bytes() == b"fps 30\n"
    assert temporaries(tmp_path) == []


def _acl(*entries) -> bytes:
    """A POSIX ACL as the kernel stores it in system.posix_acl_access."""
    return struct.pack("<I", 2) + b"".join(struct.pack("<HHI", *e) for e in entries)


def test_extended_attributes_and_acls_are_kept(tmp_path):
    target = tmp_path / "a.track"
    target.write_bytes(b"fps 24\n")
    if not xattrs_supported(target):
        pytest.skip("no extended attributes on this file system")
    os.setxattr(target, "user.test", b"kept \x00 bytes")
    # owner rw, user 1000 rw, group r, mask rw, other none
    acl = _acl(
        (1, 6, 0xFFFFFFFF),
        (2, 6, USER),
        (4, 4, 0xFFFFFFFF),
        (0x10, 6, 0xFFFFFFFF),
        (0x20, 0, 0xFFFFFFFF),
    )
    try:
        os.setxattr(target, "system.posix_acl_access", acl)
    except OSError:
        acl = None  # no ACLs on this file system; the user attribute still counts
    before = {n: os.getxattr(target, n) for n in os.listxattr(target)}
    mode = target.stat().st_mode
    atomic_write(target, b"fps 30\n")
    after = {n: os.getxattr(target, n) for n in os.listxattr(target)}
    assert after == before and after["user.test"] == b"kept \x00 bytes"
    if acl is not None:
        assert after["system.posix_acl_access"] == acl
    assert target.stat().st_mode == mode


def _as_user(fn, groups=()) -> int:
    """Run ``fn`` in a forked child that is uid/gid 1000 (and a member of
    ``groups``); its exit code."""
    pid = os.fork()
    if pid == 0:
        code = 70
        try:
            os.setgroups(list(groups))
            os.setgid(USER)
            os.setuid(USER)
            code = fn()
        finally:
            os._exit(code)
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status)


@needs_root
def test_a_file_the_user_may_not_write_is_refused(shared):
    target = shared / "theirs.track"
    target.write_bytes(b"fps 24\n")
    os.chmod(target, 0o644)  # root's; the folder is writable by everyone

    def save():
        try:
            atomic_write(target, b"fps 30\n")
        except SaveRefused as exc:
            return 3 if "not writable by you; use --force/save anyway" in str(exc) else 4
        return 0

    assert _as_user(save) == 3
    assert target.read_bytes() == b"fps 24\n" and target.stat().st_uid == 0
    assert temporaries(shared) == []

    def forced():
        atomic_write(target, b"fps 30\n", force=True)
        return 0

    assert _as_user(forced) == 0
    assert target.read_bytes() == b"fps 30\n"  # replaced; now the user's own file
    assert target.stat().st_uid == USER and target.stat().st_mode & 0o777 == 0o644


@needs_root
def test_a_user_saving_keeps_the_group_of_the_file_when_a_member(shared):
    target = shared / "mine.track"
    target.write_bytes(b"fps 24\n")
    os.chown(target, USER, 100)
    os.chmod(target, 0o664)

    def save():
        atomic_write(target, b"fps 30\n")
        return 0

    assert _as_user(save, groups=[100]) == 0  # a member of group 100: the group is kept
    st = target.stat()
    assert target.read_bytes() == b"fps 30\n"
    assert (st.st_uid, st.st_gid, st.st_mode & 0o777) == (USER, 100, 0o664)
    assert _as_user(save) == 0  # not a member: the save still works, in the user's group
    assert target.stat().st_gid == USER


def test_a_read_only_file_is_refused_even_as_root_unless_forced(tmp_path):
    target = tmp_path / "ro.track"
    target.write_bytes(b"fps 24\n")
    os.chmod(target, 0o444)
    with pytest.raises(SaveRefused, match="read-only") as info:
        atomic_write(target, b"fps 30\n")
    assert isinstance(info.value, PermissionError) and info.value.path == str(target)
    assert target.read_bytes() == b"fps 24\n" and temporaries(tmp_path) == []
    atomic_write(target, b"fps 30\n", force=True)
    assert target.read_bytes() == b"fps 30\n" and target.stat().st_mode & 0o777 == 0o444


def test_cli_refuses_a_read_only_track_and_force_replaces_it(tmp_path, capsys):
    target = tmp_path / "ro.track"
    target.write_bytes(b"fps 24\n")
    os.chmod(target, 0o444)
    assert main(["mark", "add", str(target), "3", "a"]) == 1
    err = capsys.readouterr().err
    assert "read-only" in err and "--force" in err
    assert target.read_bytes() == b"fps 24\n"
    assert main(["mark", "add", str(target), "3", "a", "--force"]) == 0
    assert b"mark 3 a" in target.read_bytes()
    for argv in (
        ["event", "add", str(target), "head", "4", "open"],
        ["event", "move", str(target), "head", "4", "5"],
        ["event", "rm", str(target), "head", "5"],
        ["shift", str(target), "2"],
        ["fps", str(target), "30", "--keep-frames"],
        ["mark", "rm", str(target), "5"],
    ):
        before = target.read_bytes()
        assert main(argv) == 1, argv
        assert target.read_bytes() == before
        assert main([*argv, "--force"]) == 0, argv
        assert target.read_bytes() != before
    capsys.readouterr()
    target.write_bytes(b"fps   30\n")
    assert main(["fmt", str(target), "--write"]) == 1
    assert target.read_bytes() == b"fps   30\n"
    assert main(["fmt", str(target), "--write", "--force"]) == 0
    assert target.read_bytes() == b"fps 30\n"


def test_hard_links_all_see_the_new_text(tmp_path):
    a = tmp_path / "a.track"
    b = tmp_path / "b.track"
    a.write_bytes(b"fps 24\n")
    os.chmod(a, 0o640)
    os.link(a, b)
    inode = a.stat().st_ino
    atomic_write(a, b"fps 30\n")
    assert b.read_bytes() == b"fps 30\n" == a.read_bytes()
    assert a.stat().st_ino == inode == b.stat().st_ino and a.stat().st_nlink == 2
    atomic_write(b, b"fps 25\n")  # shorter and longer both truncate right
    assert a.read_bytes() == b"fps 25\n"
    atomic_write(b, b"fps 25\n" + b"# more\n" * 1000)
    assert a.read_bytes().count(b"# more") == 1000
    assert temporaries(tmp_path) == []


# The child blocks in its first fsync (the temporary is written, not renamed):
# the write window.  A patch in the child, not a hook in the code.
BLOCKING_SAVE = """
import importlib, os, sys, time
save = importlib.import_module("soundsync_tui.model.save")  # the module, not model.save()
def fsync(fd):
    print("ready", flush=True)
    time.sleep(120)
save.os.fsync = fsync
save.atomic_write(sys.argv[1], b"new " * 100000)
"""


def _killed_mid_save(target: Path) -> int:
    proc = subprocess.Popen(
        [sys.executable, "-c", BLOCKING_SAVE, str(target)], stdout=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout.readline().strip() == "ready"
        os.kill(proc.pid, signal.SIGKILL)
        assert proc.wait(timeout=30) == -signal.SIGKILL
    finally:
        if proc.poll() is None:
            proc.kill()
    return proc.pid


def test_a_save_killed_mid_way_leaves_a_temporary_the_next_save_removes(tmp_path):
    target = tmp_path / "a.track"
    target.write_bytes(b"fps 24\n")
    pid = _killed_mid_save(target)
    left = temporaries(tmp_path)
    assert len(left) == 1 and left[0].startswith(f".a.track.{pid}.") and left[0].endswith(".tmp")
    assert target.read_bytes() == b"fps 24\n"  # the old file, whole
    # a live process's temporary is never touched
    live = tmp_path / f".a.track.{os.getppid()}.abcdefgh.tmp"
    live.write_bytes(b"in progress")
    atomic_write(target, b"fps 30\n")
    assert target.read_bytes() == b"fps 30\n"
    assert temporaries(tmp_path) == [live.name]


def test_the_opener_can_clean_stale_temporaries(tmp_path):
    target = tmp_path / "a.track"
    target.write_bytes(b"fps 24\n")
    _killed_mid_save(target)
    other = tmp_path / "b.track"
    other.write_bytes(b"fps 24\n")
    _killed_mid_save(other)
    old_style = tmp_path / ".a.track.k2j4_x9q.tmp"  # tempfile's names, before the pid
    old_style.write_bytes(b"x")
    young = tmp_path / ".a.track.m3n4b5v6.tmp"
    young.write_bytes(b"x")
    hour_ago = time.time() - 7200
    os.utime(old_style, (hour_ago, hour_ago))
    assert clean_stale_temporaries(target) == []
    left = temporaries(tmp_path)
    assert young.name in left and old_style.name not in left
    assert not any(n.startswith(".a.track.") and n != young.name for n in left)
    assert any(n.startswith(".b.track.") for n in left)  # another file's: left alone


def test_a_killed_in_place_save_keeps_a_backup_only_when_it_matters(tmp_path):
    a = tmp_path / "a.track"
    a.write_bytes(b"fps 24\n")
    os.link(a, tmp_path / "b.track")
    _killed_mid_save(a)  # dies writing the backup: the file is untouched
    assert len([n for n in temporaries(tmp_path) if n.endswith(".bak")]) == 1
    assert a.read_bytes() == b"fps 24\n"
    assert clean_stale_temporaries(a) == []
    assert temporaries(tmp_path) == []
    # a backup whose file no longer holds its bytes (the overwrite died) is kept
    stale = tmp_path / ".a.track.999999999.abcdefgh.bak"
    stale.write_bytes(b"fps 12\n")
    assert clean_stale_temporaries(a) == [stale]
    assert stale.exists()


def test_a_failing_in_place_save_restores_the_old_bytes(tmp_path, monkeypatch):
    save_module = importlib.import_module("soundsync_tui.model.save")

    a = tmp_path / "a.track"
    a.write_bytes(b"fps 24\n")
    os.link(a, tmp_path / "b.track")
    real = save_module._overwrite
    calls = []

    def overwrite(fh, data):
        calls.append(data)
        if len(calls) == 1:
            fh.seek(0)
            fh.write(data[:3])
            raise OSError(28, "No space left on device")
        real(fh, data)

    monkeypatch.setattr(save_module, "_overwrite", overwrite)
    with pytest.raises(OSError, match="No space"):
        atomic_write(a, b"fps 30 and much more\n")
    assert a.read_bytes() == b"fps 24\n" and temporaries(tmp_path) == []


def test_a_new_file_follows_the_umask_without_changing_it(tmp_path, monkeypatch):
    """The umask is read, never set to 0 and back: workers (the waveform cache,
    recovery copies) write through atomic_write while other threads create files."""
    import importlib
    import stat as _stat

    save_module = importlib.import_module("soundsync_tui.model.save")
    old = os.umask(0o027)
    try:

        def no_umask(_value):
            raise AssertionError("atomic_write changed the process umask")

        monkeypatch.setattr(save_module.os, "umask", no_umask)
        target = tmp_path / "new.track"
        save_module.atomic_write(target, b"fps 24\n")
        monkeypatch.undo()
        assert _stat.S_IMODE(target.stat().st_mode) == 0o640
    finally:
        os.umask(old)


def test_many_files_are_cleaned_with_one_listing_of_their_folder(tmp_path, monkeypatch):
    """A batch writing thousands of tracks into one folder cleans their stale
    temporaries with one listing, and removes what one-by-one cleaning removes."""
    from soundsync_tui.model import stale_temporaries

    dead = 999_999_999  # no such process
    names = ["a.track", "b.c.track", "line 7.track"]
    made = {}
    for name in names:
        (tmp_path / name).write_bytes(b"fps 24\n")
        made[name] = [
            tmp_path / f".{name}.{dead}.abcdefgh.tmp",  # a killed save's
            tmp_path / f".{name}.{os.getpid()}.abcdefgh.tmp",  # this live process's
        ]
    old_style = tmp_path / ".b.c.track.k2j4_x9q.tmp"
    hour_ago = time.time() - 7200
    other = tmp_path / f".d.track.{dead}.abcdefgh.tmp"  # a file not in the batch
    for p in [*sum(made.values(), []), old_style, other]:
        p.write_bytes(b"x")
    os.utime(old_style, (hour_ago, hour_ago))
    listings = []
    real_scandir = os.scandir
    monkeypatch.setattr(
        stale_temporaries.os, "scandir", lambda f: listings.append(f) or real_scandir(f)
    )
    assert stale_temporaries.clean_stale_temporaries_of([tmp_path / n for n in names]) == []
    assert len(listings) == 1
    left = set(temporaries(tmp_path))
    assert left == {made[n][1].name for n in names} | {other.name}
