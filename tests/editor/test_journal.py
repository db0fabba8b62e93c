"""The edit journal (journal.py, editlog.py): one JSON line per edit, written
and fsynced as the edit is made, one file per editor, private (0600 in a 0700
folder); the next start offers a gone editor's journal and restores its
edits.  A journal left by a real process that has ended is offered."""

from __future__ import annotations

import json
import stat
import subprocess
import sys
import textwrap
import time

import pytest

from soundsync_dev.settle import started
from soundsync_tui.editlog import EditLog, Hunk, replay, split_lines
from soundsync_tui.journal import journals_for, read_journal
from soundsync_tui.recovery import Recovery, recovery_dir
from tests.editor.conftest import make

OURS = b"event 2 closed flat 1.0"


def _mode(path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


async def _until(pilot, predicate, timeout=10.0):
    end = time.monotonic() + timeout
    while not predicate() and time.monotonic() < end:
        await pilot.pause(0.02)
    return predicate()


def _app(track):
    app, services = make(track)
    services.recovery = Recovery.for_session(services.session, idle=3600, longest=3600)
    return app, services


# -- the log and its replay ---------------------------------------------------------------
BASE = "".join(f"line {i}\n" for i in range(12))


def test_each_edit_is_a_hunk_of_its_lines_and_an_undo_removes_it():
    log = EditLog(BASE)
    one = BASE.replace("line 3\n", "line 3\nA\n")
    assert log.record(one, "A")[0] == "add"
    two = one.replace("line 9\n", "NINE\n")
    op, hunk = log.record(two, "B")
    assert (op, hunk.at, hunk.old, hunk.new) == ("add", 10, ["line 9\n"], ["NINE\n"])
    assert log.record(one, "undo B")[0] == "pop" and [h.label for h in log.hunks] == ["A"]
    assert log.record(one, "nothing")[0] == "none"


def test_replay_finds_the_place_again_and_names_what_no_longer_applies():
    log = EditLog(BASE)
    ours = BASE.replace("line 3\n", "line 3\nA\n").replace("line 9\n", "NINE\n")
    log.record(BASE.replace("line 3\n", "line 3\nA\n"), "insert A")
    log.record(ours, "rewrite 9")
    theirs = "new head\nnew head 2\n" + BASE.replace("line 9\n", "their 9\n")
    lines, applied, conflicts = replay(split_lines(theirs), log.hunks)
    text = "".join(lines)
    assert "line 3\nA\nline 4\n" in text and text.startswith("new head\n")
    assert [h.label for h in applied] == ["insert A"]
    assert [h.label for h in conflicts] == ["rewrite 9"]  # they changed that line
    assert "their 9\n" in text and "NINE" not in text


def test_hunks_keep_any_text_through_json():
    hunk = Hunk(3, ["a\udcff\x1b\n"], ["\u2028b\x0c\n"], ["x\n"], [], "odd")
    assert Hunk.from_json(json.loads(json.dumps(hunk.to_json()))) == hunk
    assert split_lines("a\x0cb\u2028c\nd") == ["a\x0cb\u2028c\n", "d"]


# -- the journal file ------------------------------------------------------------------
async def test_the_journal_has_every_edit_at_once_and_is_private(demo):
    app, services = _app(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.pause()
        await pilot.press("l", "l", "2", "l", "l", "3", "left_square_bracket")
        journal = services.keeper.journal
        found = read_journal(journal.path)  # written already: no timer, no quit
        assert [h.label for h in found.hunks] == [
            "insert closed at 2",
            "insert wide at 4",
            "value 0.9",  # the nudge says the value it set (#12)
        ]
        assert _mode(journal.path) == 0o600 and _mode(journal.path.parent) == 0o700
        assert str(services.started * 1000).split(".")[0] in journal.path.name
        await pilot.press("u")
        assert len(read_journal(journal.path).hunks) == 2
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert not journal.path.exists()  # saved: nothing to recover
        await pilot.press("l", "2")
        assert len(read_journal(journal.path).hunks) == 1
        await pilot.press("u")
        assert not journal.path.exists()  # undone back to the saved state
    assert OURS in demo.read_bytes()


def test_a_recovery_copy_of_a_private_track_is_private(demo):
    demo.chmod(0o600)
    app, services = _app(demo)
    s = services.session
    s.move_to(2)
    assert s.insert_key(2)
    path = services.recovery.write(s)
    assert path is not None and OURS in path.read_bytes()
    assert _mode(path) == 0o600 and _mode(path.parent) == 0o700


WRITER = textwrap.dedent(
    """
    import sys
    from soundsync_tui.loading import load_session
    from soundsync_tui.recovery import Recovery

    services = load_session([sys.argv[1], "--no-audio"])
    services.recovery = Recovery.for_session(services.session, idle=3600, longest=3600)
    s = services.session
    for frame in (1, 3):
        s.move_to(frame)
        assert s.insert_key(2)
        services.on_change()
    print(services.keeper.journal.path)
    # ends without saving or quitting: as a killed editor
    """
)


async def test_a_gone_editors_journal_is_offered_and_restored(demo):
    done = subprocess.run(
        [sys.executable, "-c", WRITER, str(demo)], capture_output=True, text=True, check=True
    )
    from pathlib import Path

    left = Path(done.stdout.strip())
    assert left.exists() and left.parent == recovery_dir()
    assert [f.path for f in journals_for(recovery_dir(), str(demo))] == [left]
    original = demo.read_bytes()
    app, services = _app(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        assert await _until(pilot, lambda: app.screen.query("#restore"))
        question = str(app.screen.query_one("Label").render())
        assert "2 unsaved edits of frog.track from an editor that stopped at" in question
        assert "insert closed at 1, insert closed at 3): restore?" in question
        await pilot.pause(0.1)
        await pilot.click("#restore")
        assert await _until(pilot, lambda: "restored 2 edits" in services.session.message)
        assert services.session.dirty and demo.read_bytes() == original
        assert not left.exists()  # this editor's now (in its own journal)
        assert len(read_journal(services.keeper.journal.path).hunks) == 2
        await pilot.press("ctrl+s")  # at once (test_reload_keys.py)
        assert await _until(pilot, lambda: b"event 1 closed" in demo.read_bytes())
    data = demo.read_bytes()
    assert b"event 1 closed flat 1.0" in data and b"event 3 closed flat 1.0" in data


async def test_discard_removes_a_gone_editors_journal(demo):
    subprocess.run([sys.executable, "-c", WRITER, str(demo)], capture_output=True, check=True)
    app, services = _app(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        assert await _until(pilot, lambda: app.screen.query("#discard"))
        await pilot.pause(0.1)
        await pilot.click("#discard")
        await pilot.pause()
        assert not services.session.dirty
    assert journals_for(recovery_dir(), str(demo)) == []


async def test_a_journal_with_the_copys_edits_is_asked_once_with_the_copy(demo):
    """A copy written on SIGHUP and the journal of the same editor hold the same
    edits: only the copy is offered, and discarding it discards the journal."""
    writer = WRITER.replace(
        "print(services.keeper.journal.path)",
        "services.recovery.write(s)\nprint(services.keeper.journal.path)",
    )
    subprocess.run([sys.executable, "-c", writer, str(demo)], capture_output=True, check=True)
    assert len(journals_for(recovery_dir(), str(demo))) == 1
    app, services = _app(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        assert await _until(pilot, lambda: app.screen.query("#discard"))
        await started(pilot)  # the recovery question and the file guards' have both run
        assert len(app.screen_stack) == 2  # one question, not two
        assert "recovery copy" in str(app.screen.query_one("Label").render())
        await pilot.click("#discard")
        assert await _until(pilot, lambda: len(app.screen_stack) == 1)
        await started(pilot)  # nothing else is asked after it
        assert len(app.screen_stack) == 1 and not services.session.dirty
    assert journals_for(recovery_dir(), str(demo)) == []
    assert not services.recovery.path.exists()


def test_hunks_are_the_changed_whole_lines(monkeypatch):
    """The fast (chunked) comparison finds the same hunk as a line-by-line one,
    whatever the text (lines without an end, edits inside a line)."""
    import random

    from soundsync_tui import editlog

    def by_lines(old, new):
        o, n = split_lines(old), split_lines(new)
        a = 0
        while a < len(o) and a < len(n) and o[a] == n[a]:
            a += 1
        e = 0
        while e < len(o) - a and e < len(n) - a and o[-1 - e] == n[-1 - e]:
            e += 1
        return (a, o[a : len(o) - e], n[a : len(n) - e], o[max(0, a - 2) : a], o[len(o) - e :][:2])

    rnd = random.Random(10)
    for chunk in (3, 1 << 14):
        monkeypatch.setattr(editlog, "_CHUNK", chunk)
        for _ in range(3000):
            pieces = ("a", "b", "ab", "", "x y")
            old = "".join(
                rnd.choice(pieces) + rnd.choice(("\n", "\n", "")) for _ in range(rnd.randint(0, 12))
            )
            new = list(old)
            for _ in range(rnd.randint(1, 3)):
                i = rnd.randint(0, len(new))
                if rnd.random() < 0.5 and new:
                    del new[min(i, len(new) - 1)]
                else:
                    new.insert(i, rnd.choice("ab\n"))
            new = "".join(new)
            hunk = editlog.hunk_of(old, new)
            if old == new:
                assert hunk is None
                continue
            assert (hunk.at, hunk.old, hunk.new, hunk.before, hunk.after) == by_lines(old, new)
            # told how much surely did not change (any true part): the same hunk
            top = min(len(old), len(new))
            head = next(i for i in range(top + 1) if i == top or old[i] != new[i])
            tail = next(
                i
                for i in range(top + 1)
                if i == top or old[len(old) - 1 - i] != new[len(new) - 1 - i]
            )
            same = (rnd.randint(0, head), rnd.randint(0, tail))
            assert editlog.hunk_of(old, new, "edit", same) == hunk
            lines, applied, conflicts = replay(split_lines(old), [hunk])
            assert "".join(lines) == new and not conflicts


def test_each_line_is_fsynced_by_the_journals_thread_not_the_keys(tmp_path, monkeypatch):
    """The line is in the file when the edit returns (a kill -9 keeps it); its
    fsync runs in the journal's thread, covers every line, and stops with remove."""
    import os
    import threading

    from soundsync_tui.journal import Journal

    real, calls, gate, entered = os.fsync, [], threading.Event(), threading.Event()
    gate.set()

    def spy(fd):
        entered.set()
        gate.wait(5)
        calls.append((threading.current_thread().name, os.fstat(fd).st_size))
        real(fd)

    monkeypatch.setattr(os, "fsync", spy)
    journal = Journal(tmp_path / "recovery", "x.track", None, 1.0)
    one, two = Hunk(0, [], ["a\n"], label="one"), Hunk(1, [], ["b\n"], label="two")
    gate.clear()  # the disk is slow: the edits do not wait for it
    journal.added(one)
    journal.added(two)
    journal.popped()
    assert [h.label for h in read_journal(journal.path).hunks] == ["one"]
    assert not journal.synced(0.05)
    gate.set()
    assert journal.synced(5)
    assert {name for name, _ in calls} == {"journal-fsync"}
    assert calls[-1][1] == journal.path.stat().st_size  # the last fsync saw every line
    gate.clear()
    entered.clear()
    journal.added(two)
    assert entered.wait(5)
    threading.Timer(0.1, gate.set).start()
    journal.remove()  # waits for the running fsync before closing the descriptor
    assert not journal.path.exists() and gate.is_set()
    journal.added(one)  # a new file, a new thread
    assert journal.synced(5) and calls[-1][1] == journal.path.stat().st_size
    journal.remove()


def test_a_failed_fsync_is_raised_by_the_next_write(tmp_path, monkeypatch):
    import os

    from soundsync_tui.journal import Journal

    def broken(fd):
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(os, "fsync", broken)
    journal = Journal(tmp_path / "recovery", "x.track", None, 1.0)
    journal.added(Hunk(0, [], ["a\n"]))
    assert journal.synced(5)
    with pytest.raises(OSError, match="Input/output"):
        journal.added(Hunk(1, [], ["b\n"], label="two"))
    assert [h.label for h in read_journal(journal.path).hunks] == ["edit", "two"]  # written
    journal.remove()
