"""The track's text kept edit by edit (tracktext.py) is, after every kind of
edit, undo and redo, the text of the whole dump; an ordinary edit re-dumps
only its block, whatever cannot be placed for sure is dumped whole; a
recovery copy that differed would be journaled as one more edit."""

from __future__ import annotations

import random

from soundsync_tui.editlog import EditLog, replay, split_lines
from soundsync_tui.loading import load_session
from soundsync_tui.model import edit_base as EB
from soundsync_tui.model import edits as E
from soundsync_tui.model import range_edits as R
from soundsync_tui.model.blockfile import dump, dump_bytes
from soundsync_tui.tracktext import TrackText


def _services(track):
    return load_session([str(track), "--no-audio"])


_SHADOWS: dict = {}  # services -> an edit log fed whole dumps, without the keeper's hints


def _hunks(log) -> list:
    return [(h.at, h.old, h.new, h.before, h.after) for h in log.hunks]


def _check(services):
    """The kept text, the edit log's text and the whole dump agree; the log's
    hunks are those of a log that compares whole dumps (no hint of what did
    not change)."""
    s, keeper = services.session, services.keeper
    shadow = _SHADOWS.get(id(services))
    if shadow is None or shadow[0] is not services:
        shadow = _SHADOWS[id(services)] = (services, EditLog(keeper.log.text))
    services.on_change()
    whole = dump(s.track.doc)
    assert keeper.tracked.text() == whole
    assert keeper.log.text == whole
    # the log's hunks turn the loaded text into this one
    assert "".join(replay(split_lines(keeper.log.base), keeper.log.hunks)[0]) == whole
    shadow[1].record(whole, "edit")
    assert _hunks(keeper.log) == _hunks(shadow[1])


def test_every_kind_of_edit_undo_and_redo_keeps_the_whole_text(demo):
    services = _services(demo)
    s = services.session
    for kt in s.track.keytracks:
        assert kt.block.children  # the lanes drawn: the blocks read into lines
    edits = [
        lambda: s.apply(E.InsertEvent(s.track, "head", 2, "wide", "linear", 0.5)),
        lambda: s.apply(E.InsertEvent(s.track, "newlane", 3, "a", "flat", 1.0)),  # a new block
        lambda: s.apply(E.InsertMark(s.track, 5, "x")),
        lambda: s.apply(
            E.Compound(
                [
                    E.InsertEvent(s.track, "foot", 7, "stomp", "flat", 1.0),
                    E.InsertMark(s.track, 8, "y"),
                ],
                "two lanes",
            )
        ),
        lambda: s.apply(R.ShiftRange(s.track, 10, 20, 3, clamp=True)),
        lambda: s.apply(R.ChangeFps(s.track, 30)),
        lambda: s.apply(R.ChangeFps(s.track, 25, keep="time")),
    ]
    for edit in edits:
        edit()
        _check(services)
    s.move_to(9)
    for step in (s.cycle_smooth, lambda: s.nudge_value(0.1), lambda: s.move_events(2), s.delete):
        step()
        _check(services)
    for _ in range(len(edits) + 6):
        s.undo()
        _check(services)
    for _ in range(5):
        s.redo()
        _check(services)
    s.undo()
    s.undo()
    s.apply(E.InsertEvent(s.track, "head", 33, "open", "flat", 1.0))  # the redos dropped
    _check(services)


def test_random_inserts_moves_deletes_undos_keep_the_whole_text(demo):
    services = _services(demo)
    s = services.session
    rng = random.Random(4)
    for _ in range(120):
        s.set_lane(rng.randrange(s.lane_count()))
        s.move_to(rng.randrange(0, 60))
        choice = rng.randrange(6)
        if choice == 0:
            s.insert_key(rng.randrange(1, 4))
        elif choice == 1:
            s.delete()
        elif choice == 2:
            s.move_events(rng.choice((-2, -1, 1, 2)))
        elif choice == 3:
            s.undo()
        elif choice == 4:
            s.redo()
        else:
            s.insert_mark("z") if s.lane == 0 else s.cycle_smooth()
        _check(services)


def test_an_insert_dumps_only_its_block_and_odd_files_are_dumped_whole(tmp_path, demo):
    services = _services(demo)
    s, tracked = services.session, services.keeper.tracked
    s.move_to(3)
    s.insert_key(1)
    _check(services)
    dumps = tracked.full_dumps
    for frame in (5, 6, 7):
        s.move_to(frame)
        s.insert_key(2)
        _check(services)
    assert tracked.full_dumps == dumps  # only the edited block was written again

    # a line ending that the whole dump rewrites (no newline before another line):
    # left to the whole dump
    class Unend(E.Edit):
        label = "unend"

        def build(self):
            self.step(EB._SetEol(s.track.fps_line, ""))

    s.apply(Unend())
    _check(services)
    assert tracked.full_dumps > dumps
    s.undo()
    _check(services)


def test_a_file_without_a_final_newline_and_a_nested_block(tmp_path):
    odd = tmp_path / "odd.track"
    odd.write_bytes(
        b"fps 24\r\nbegin keytrack head\r\n\tevent 0 closed flat 1.0\r\n"
        b"\tbegin note\r\n\tx\r\n\tend\r\nend"
    )
    services = _services(odd)
    s = services.session
    for frame in (4, 8):
        s.move_to(frame)
        s.insert_key(1)
        _check(services)
    s.apply(E.InsertEvent(s.track, "tail", 3, "a", "flat", 1.0))  # a block after the last line
    _check(services)
    assert not dump(s.track.doc).endswith("endbegin keytrack tail")
    s.undo()
    _check(services)


def test_the_kept_text_follows_a_replaced_track(demo):
    services = _services(demo)
    s = services.session
    tracked = TrackText(s)
    assert tracked.text() == dump(s.track.doc)
    s.insert_key(1)
    from soundsync_tui.model.track import parse_track

    s.replace_track(parse_track(dump_bytes(s.track.doc) + b"# more\n", s.track.path))
    assert tracked.text() == dump(s.track.doc)


def test_a_copy_that_differs_from_the_log_is_journaled_as_one_more_edit(demo):
    services = _services(demo)
    keeper = services.keeper
    services.session.insert_key(1)
    services.on_change()
    hunks = len(keeper.log.hunks)
    assert keeper.verify(dump_bytes(services.session.track.doc)) is None
    assert len(keeper.log.hunks) == hunks  # the same text: nothing to add
    other = keeper.log.text + "# not what the log had\n"
    assert keeper.verify(other.encode()) is None
    assert len(keeper.log.hunks) == hunks + 1
    assert "".join(replay(split_lines(keeper.log.base), keeper.log.hunks)[0]) == other


def test_the_periodic_copy_is_checked_and_the_signal_copy_is_not(demo, tmp_path):
    from soundsync_tui.recovery import Recovery

    services = _services(demo)
    services.recovery = Recovery.for_session(services.session, idle=3600, longest=3600)
    seen = []
    services.session.insert_key(1)
    services.on_change()
    services.recovery.on_take = seen.append
    taken = services.recovery.take(services.session)
    assert seen == [taken[1]] == [dump_bytes(services.session.track.doc)]
    services.recovery.write(services.session)  # as from SIGHUP / SIGTERM
    assert len(seen) == 1
    services.quitting()


def test_a_line_after_the_last_line_without_a_newline(tmp_path):
    """A block never closed, its last line without a newline: an event put after
    that line gives it the file's line ending (as the whole dump does)."""
    odd = tmp_path / "open.track"
    odd.write_bytes(
        b"fps 24\nbegin keytrack head\n\tevent 0 closed flat 1.0\n\tevent 2 open flat 1.0"
    )
    services = _services(odd)
    s = services.session
    for kt in s.track.keytracks:
        assert kt.block.children  # the lane drawn: read into lines
    _check(services)
    for frame in (1, 5, 9):
        assert s.apply(E.InsertEvent(s.track, "head", frame, "open", "flat", 1.0)), s.message
        _check(services)
    assert "event 2 open flat 1.0\n" in dump(s.track.doc)
    s.undo()
    _check(services)


def test_the_files_check_after_an_edit_takes_the_kept_text_not_a_whole_dump(demo, monkeypatch):
    """The editor's re-check of the files (0.25 s after the keys stop) used to
    dump the whole track on the editing thread: ~40 ms on a 100k-line track."""
    import soundsync_tui.model.blockfile as blockfile

    services = _services(demo)
    s = services.session
    s.apply(E.InsertEvent(s.track, "head", 2, "wide", "linear", 0.5))
    services.on_change()
    dumped = []
    real = blockfile.dump_bytes
    monkeypatch.setattr(blockfile, "dump_bytes", lambda doc: dumped.append(doc) or real(doc))
    snapshot = s.snapshot(services.keeper.text())
    assert s.track.doc not in dumped  # the keysets' file may be dumped, the track not
    assert snapshot[0][1] == real(s.track.doc)
    assert s.snapshot()[0][1] == snapshot[0][1]  # without the kept text: the same bytes
    assert s.track.doc in dumped


def test_blocks_read_into_lines_after_the_first_text_are_not_written_again(demo, monkeypatch):
    """The first text is taken while the blocks are kept as text; the lanes are
    drawn (read into lines) after it; the first edit then writes only its own
    block's lines again (not every lane's: a whole dump on a long track)."""
    from soundsync_tui import tracktext

    services = _services(demo)
    s, tracked = services.session, services.keeper.tracked
    blocks = [kt.block for kt in s.track.keytracks]
    assert len(blocks) > 1 and all(b._children is None for b in blocks)  # kept as text
    for b in blocks:
        assert b.children  # the lanes drawn
    written = []
    real = tracktext._pieces
    monkeypatch.setattr(
        tracktext, "_pieces", lambda nodes, last: written.extend(nodes) or real(nodes, last)
    )
    s.set_lane(1)  # the first keytrack lane
    s.move_to(3)
    assert s.insert_key(1)
    _check(services)
    edited = s.keytrack().block
    assert written and all(any(line is x for x in edited.children) for line in written)
    rng = random.Random(7)
    for _ in range(40):
        s.set_lane(rng.randrange(s.lane_count()))
        s.move_to(rng.randrange(0, 60))
        rng.choice((lambda: s.insert_key(rng.randrange(1, 4)), s.delete, s.undo, s.redo))()
        _check(services)
    assert tracked.full_dumps == 0
