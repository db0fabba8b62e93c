"""Typed views (keyset, track), lookups, curves, the project folder, saving."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from soundsync_tui.model import (
    Event,
    NameEscapes,
    Project,
    atomic_write,
    dominant_key,
    load_keyset,
    load_track,
    new_track,
    parse_keyset,
    parse_track,
    save,
    weights_at,
)
from soundsync_tui.model.validate import check_project_files, find_keyset_for

DEMO = Path(__file__).resolve().parents[2] / "soundsync_tui" / "demo" / "frog"


def test_demo_keyset_view():
    ks = load_keyset(DEMO / "frog.keyset")
    assert ks.diagnostics == []
    assert ks.wire.name == "mywirefile" and ks.wire.neutral_frame == 0
    head = ks.sets["head"]
    assert head.kind == "keyset" and head.key_names == ["open", "closed", "wide", "open2", "croak"]
    assert head.key("wide").frame == 20 and head.key("wide").image == "frog.20"
    assert head.index("croak") == 4 and head.key("nope") is None and head.index("nope") == -1


def test_shapeset_view():
    ks = parse_keyset(
        "wire w 0\nbegin shapeset brow browCtl ty\n\tkey low -1 b.0\n\tkey high 1.5 b.1\nend\n"
    )
    s = ks.sets["brow"]
    assert (s.kind, s.dag, s.channel) == ("shapeset", "browCtl", "ty")
    assert [(k.name, k.value) for k in s.keys] == [("low", -1), ("high", 1.5)]


def test_demo_track_view_and_lookups():
    # the demo's earlier hand-made track (the demo's own is checked in tests/demo)
    tf = load_track(Path(__file__).resolve().parents[1] / "editor" / "classic_frog.track")
    assert tf.sound == "frog.wav" and tf.fps == 24
    assert [m.char for m in tf.marks] == ["R", "I", "f"]
    head = tf.keytrack("head")
    assert head.frames == [0, 4, 9, 14, 20, 30, 40]
    assert head.event_at(14).key == "wide" and head.event_at(15) is None
    assert head.index_before(13) == 2 and head.index_before(-1) == -1 and head.index_before(99) == 6
    assert [e.frame for e in head.events_between(4, 20)] == [4, 9, 14, 20]
    assert head.next_after(14).frame == 20 and head.prev_before(14).frame == 9
    assert tf.last_frame() == 40 and tf.keytrack("nope") is None
    assert [m.char for m in tf.marks_between(0, 14)] == ["R", "I"]


def test_large_clean_keytracks_are_read_in_bulk_and_events_made_on_use():
    rows = "".join(
        f"\tevent {i * 2} {'open' if i % 3 else 'closed'} flat 0.5\n" for i in range(500)
    )
    text = "fps 24\nbegin keytrack head\n" + rows + "end\n"
    tf = parse_track(text)
    kt = tf.keytrack("head")
    assert kt.block._children is None and kt._columns is not None  # nothing made yet
    assert kt.frames[:3] == [0, 2, 4] and kt.key_set() == {"open", "closed"}
    assert tf.diagnostics == []
    from soundsync_tui.model import dump

    assert dump(tf.doc) == text and kt.block._children is None
    ev = kt.event_at(20)
    assert (ev.key, ev.smooth, ev.value, ev.line.lineno) == ("open", "flat", 0.5, 13)
    assert ev.line is kt.block.children[10] and len(kt.events) == 500
    assert dump(tf.doc) == text


def test_fractional_frames_keep_their_spelling():
    text = "fps 24\nbegin keytrack a\n\tevent 1.50 k flat 1.0\nend\n"
    tf = parse_track(text)
    assert tf.keytrack("a").frames == [1.5]
    from soundsync_tui.model import dump

    assert dump(tf.doc) == text


def test_new_track():
    tf = new_track(25, "a.wav")
    from soundsync_tui.model import dump

    assert dump(tf.doc) == "sound a.wav\nfps 25\n" and tf.diagnostics == []


# -- curves (FORMAT-NOTES §10) -------------------------------------------------
def ev(frame, key, smooth="flat", value=1.0):
    return Event(frame, key, smooth, value)


def test_weights_before_first_event_at_events_and_after_last():
    events = [ev(10, "a"), ev(20, "b", "linear", 0.5)]
    assert weights_at(events, 5) == {}
    assert weights_at(events, 10) == {"a": 1.0}
    assert weights_at(events, 20) == {"b": 0.5}
    assert weights_at(events, 99) == {"b": 0.5}
    assert weights_at([], 3) == {}
    assert dominant_key(events, 5) is None


def test_linear_is_a_straight_segment():
    events = [ev(0, "a"), ev(10, "b", "linear")]
    w = weights_at(events, 2.5)
    assert w["a"] == pytest.approx(0.75) and w["b"] == pytest.approx(0.25)


def test_flat_eases_with_zero_tangents():
    events = [ev(0, "a"), ev(10, "a", "flat", 0.0)]
    near_start = weights_at(events, 0.1)["a"]
    assert 1.0 - near_start < 0.001  # much flatter than linear's 0.01
    assert weights_at(events, 5)["a"] == pytest.approx(0.5)


def test_smooth_follows_neighbours_and_passes_through_keys():
    events = [
        ev(0, "a", value=0.0),
        ev(10, "a", value=1.0),
        ev(20, "a", "smooth", 2.0),
        ev(30, "a", value=3.0),
    ]
    # on a straight line of values, Catmull-Rom reproduces the line
    assert weights_at(events, 15)["a"] == pytest.approx(1.5)
    assert weights_at(events, 20)["a"] == pytest.approx(2.0)


def test_dominant_key():
    events = [ev(0, "a"), ev(10, "b", "linear")]
    assert dominant_key(events, 3) == "a" and dominant_key(events, 7) == "b"
    assert dominant_key(events, 5) == "b"  # a tie goes to the later event


def test_weights_of_the_demo_are_finite_everywhere():
    import math

    tf = load_track(DEMO / "frog.track")
    for kt in tf.keytracks:
        for f in range(-5, 50):
            for w in weights_at(kt.events, f + 0.5).values():
                assert math.isfinite(w)


# -- project (FORMAT-NOTES §13) ---------------------------------------------------
def make_project(tmp_path):
    root = tmp_path / "proj"
    (root / "pix").mkdir(parents=True)
    (root / "sound").mkdir()
    (root / "shots" / "s1").mkdir(parents=True)
    (root / "pix" / "frog.0").write_bytes(b"x")
    (root / "sound" / "a.wav").write_bytes(b"x")
    return root


def test_project_is_found_by_walking_up(tmp_path):
    root = make_project(tmp_path)
    track = root / "shots" / "s1" / "t.track"
    track.write_text("fps 24\n")
    p = Project.find(track)
    assert p.root == root.resolve()
    assert p.image_path("frog.0") == root.resolve() / "pix" / "frog.0"
    assert p.wire_path("w") == root.resolve() / "wire" / "w"
    assert p.sound_path("a.wav", track) == root.resolve() / "sound" / "a.wav"
    (track.parent / "a.wav").write_bytes(b"y")
    assert p.sound_path("a.wav", track) == track.parent.resolve() / "a.wav"
    assert Project.find(track, explicit=tmp_path).root == tmp_path.resolve()
    lone = tmp_path / "elsewhere"
    lone.mkdir()
    assert Project.find(lone / "x.track").root == lone.resolve()


@pytest.mark.parametrize("name", ["../x", "/abs", "a/../../x", "~/x", "..\\x"])
def test_project_refuses_names_that_escape(tmp_path, name):
    p = Project(make_project(tmp_path))
    for method in (p.image_path, p.wire_path, p.sound_path):
        with pytest.raises(NameEscapes):
            method(name)


def test_missing_images_and_sounds_are_warnings(tmp_path):
    root = make_project(tmp_path)
    ks = parse_keyset(
        "wire w 0\nbegin keyset a\n\tkey k 0 frog.0\n\tkey j 1 frog.1\nend\n",
        str(root / "a.keyset"),
    )
    [d] = check_project_files(ks, Project(root))
    assert (d.code, d.severity, d.line) == ("image-not-found", "warning", 4)
    tf = parse_track("sound b.wav\nfps 24\n", str(root / "t.track"))
    [d] = check_project_files(tf, Project(root))
    assert (d.code, d.severity, d.line) == ("sound-not-found", "warning", 1)
    ok = parse_track("sound a.wav\nfps 24\n", str(root / "t.track"))
    assert check_project_files(ok, Project(root)) == []


def test_load_keyset_with_a_project_reports_missing_images(tmp_path):
    root = make_project(tmp_path)
    (root / "a.keyset").write_text(
        "wire w 0\nbegin keyset a\n\tkey k 0 frog.0\n\tkey j 1 nope.1\nend\n"
    )
    assert load_keyset(root / "a.keyset").diagnostics == []
    [d] = load_keyset(root / "a.keyset", project=Project(root)).diagnostics
    assert (d.code, d.line) == ("image-not-found", 4)


def test_find_keyset_for_picks_the_file_holding_the_keytracks(tmp_path):
    root = make_project(tmp_path)
    (root / "other.keyset").write_text("wire w 0\nbegin keyset foot\n\tkey a 0 x\nend\n")
    (root / "face.keyset").write_text("wire w 0\nbegin keyset head\n\tkey a 0 x\nend\n")
    (root / "notes.txt").write_text("just notes\n")  # not a keyset file: skipped
    track = root / "shots" / "s1" / "t.track"
    track.write_text("fps 24\nbegin keytrack head\nend\n")
    tf = load_track(track)
    found = find_keyset_for(tf, Project.find(track))
    assert found is not None and "head" in found.sets


# -- saving -------------------------------------------------------------------------
def test_save_is_atomic_keeps_mode_and_follows_symlinks(tmp_path):
    target = tmp_path / "real.track"
    target.write_bytes(b"fps 24\r\n")
    os.chmod(target, 0o640)
    link = tmp_path / "link.track"
    link.symlink_to(target)
    tf = load_track(link)
    from soundsync_tui.model import ChangeFps

    ChangeFps(tf, 30).apply()
    save(tf)
    assert link.is_symlink() and target.read_bytes() == b"fps 30\r\n"
    assert oct(target.stat().st_mode & 0o777) == oct(0o640)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.track", "real.track"]


def test_atomic_write_leaves_the_old_file_when_writing_fails(tmp_path):
    target = tmp_path / "a.track"
    target.write_bytes(b"old")

    with pytest.raises(TypeError):
        atomic_write(target, "not bytes")  # type: ignore[arg-type]
    assert target.read_bytes() == b"old" and [p.name for p in tmp_path.iterdir()] == ["a.track"]


def test_importing_the_model_does_not_import_textual():
    code = (
        "import sys, soundsync_tui.model, soundsync_tui.model.fmt, "
        "soundsync_tui.model.validate; "
        "print('textual' in sys.modules or any(m.startswith('textual.') for m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
