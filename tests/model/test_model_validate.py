"""One test per validation rule (the manual's and FORMAT-NOTES'), each checking
the code, severity and place, and that the rest of the file stays loaded."""

from __future__ import annotations

import pytest

from soundsync_tui.model import parse_keyset, parse_track
from soundsync_tui.model.validate import check_track_against

KS = """wire w 0
begin keyset head
\tkey open 0 frog.0
\tkey closed 10 frog.10
end
begin shapeset brow browCtl ty
\tkey low 0 b.0
\tkey high 1 b.1
end
"""


def codes(diags):
    return [d.code for d in diags]


def only(diags, code):
    found = [d for d in diags if d.code == code]
    assert found, f"no {code} in {[str(d) for d in diags]}"
    return found


def test_clean_files_have_no_diagnostics():
    assert parse_keyset(KS).diagnostics == []
    tf = parse_track("fps 24\nbegin keytrack head\n\tevent 1 open flat 1.0\nend\n")
    assert tf.diagnostics == [] and check_track_against(tf, parse_keyset(KS)) == []


def test_duplicated_keyset_is_not_loaded_and_both_places_are_named():
    ks = parse_keyset(KS + "begin keyset head\n\tkey x 1 a\nend\n")
    dups = only(ks.diagnostics, "duplicate-keyset")
    assert [d.line for d in dups] == [2, 10] and all(d.severity == "error" for d in dups)
    assert all("lines 2, 10" in d.message for d in dups)
    assert "head" not in ks.sets and "brow" in ks.sets
    assert ks.rejected == {"head": [2, 10]}


def test_keysets_and_shapesets_share_one_namespace():
    ks = parse_keyset(KS + "begin keyset brow\n\tkey x 1 a\nend\n")
    assert len(only(ks.diagnostics, "duplicate-keyset")) == 2 and "brow" not in ks.sets


def test_one_neutral_frame():
    ks = parse_keyset("wire w 0\nwire w2 5\n" + KS.split("\n", 1)[1])
    [d] = only(ks.diagnostics, "neutral-frame")
    assert (d.severity, d.line, d.column) == ("error", 2, 9) and "line 1" in d.message
    assert ks.wire.neutral_frame == 0 and "head" in ks.sets


def test_shapeset_needs_two_values():
    ks = parse_keyset("wire w 0\nbegin shapeset s dag ch\n\tkey only 0 a\nend\n")
    [d] = only(ks.diagnostics, "shapeset-values")
    assert (d.severity, d.line) == ("error", 2) and "two" in d.message
    assert ks.sets["s"].dag == "dag" and ks.sets["s"].channel == "ch"


def test_key_without_image_is_an_error_without_geometry():
    ks = parse_keyset("wire w 0\nbegin keyset a\n\tkey k 1\n\tkey j 2 j.2\nend\n")
    [d] = only(ks.diagnostics, "key-without-image")
    assert (d.severity, d.line, d.column) == ("error", 3, 9) and "-nogeom" in d.message
    assert ks.sets["a"].key_names == ["k", "j"]  # still loaded
    assert "key-without-image" not in codes(
        parse_keyset("wire w 0\nbegin keyset a\n\tkey k 1\nend\n", nogeom=False).diagnostics
    )


def test_duplicate_key_in_a_keyset():
    ks = parse_keyset("wire w 0\nbegin keyset a\n\tkey k 1 a\n\tkey k 2 b\nend\n")
    [d] = only(ks.diagnostics, "duplicate-key")
    assert d.line == 4 and "line 3" in d.message and len(ks.sets["a"].keys) == 1


@pytest.mark.parametrize(
    "token", ["１.０", "١٢", "1_0", "nan", "inf", "1e400", "0x10", "1.2.3", "", "+", "½", "1e"]
)
def test_numbers_are_ascii_and_finite(token):
    tf = parse_track(
        f"fps 24\nbegin keytrack a\n\tevent {token or '-'} k flat 1.0\n\tevent 5 k flat 1.0\nend\n"
    )
    [d] = only(tf.diagnostics, "bad-number")
    assert (d.severity, d.line, d.column) == ("error", 3, 8)
    assert [e.frame for e in tf.keytrack("a").events] == [5]


@pytest.mark.parametrize(
    "token,value",
    [("12", 12), ("-3", -3), ("0.5", 0.5), (".5", 0.5), ("1e3", 1000), ("+2", 2), ("12.", 12)],
)
def test_ascii_numbers_are_accepted(token, value):
    ks = parse_keyset(f"wire w {token}\n")
    assert ks.wire.neutral_frame == value and "bad-number" not in codes(ks.diagnostics)


def test_bad_number_messages_say_why():
    tf = parse_track("fps １２\n")
    assert "ASCII" in only(tf.diagnostics, "bad-number")[0].message
    tf = parse_track("fps 1_0\n")
    assert "'_'" in only(tf.diagnostics, "bad-number")[0].message


def test_statements_with_missing_or_extra_arguments():
    tf = parse_track(
        "fps\nsound a b\nbegin keytrack a\n\tevent 1\n\tevent 2 k flat 1 extra\n"
        "end\nbegin marktrack\n\tmark 1\nend\n"
    )
    bad = only(tf.diagnostics, "bad-arguments")
    assert [d.line for d in bad] == [1, 2, 4, 5, 8]
    assert [e.frame for e in tf.keytrack("a").events] == [2]


def test_keytrack_that_names_no_keyset():
    tf = parse_track("fps 24\nbegin keytrack mouth\n\tevent 1 open flat 1\nend\n")
    [d] = check_track_against(tf, parse_keyset(KS))
    assert (d.code, d.severity, d.line, d.column) == ("unknown-keyset", "error", 2, 16)
    assert "head" in d.message and "brow" in d.message


def test_keytrack_naming_a_rejected_duplicate_keyset():
    ks = parse_keyset(KS + "begin keyset head\n\tkey x 1 a\nend\n")
    tf = parse_track("fps 24\nbegin keytrack head\n\tevent 1 open flat 1\nend\n")
    [d] = check_track_against(tf, ks)
    assert d.code == "unknown-keyset" and "more than once" in d.message


def test_event_key_not_in_its_keyset():
    tf = parse_track(
        "fps 24\nbegin keytrack brow\n\tevent 1 low flat 1\n\tevent 2 open flat 1\nend\n"
    )
    [d] = check_track_against(tf, parse_keyset(KS))
    assert (d.code, d.line, d.column) == ("unknown-key", 4, 10) and "low, high" in d.message


def test_track_without_keyset_is_a_warning():
    tf = parse_track("fps 24\nbegin keytrack brow\n\tevent 1 low flat 1\nend\n")
    [d] = check_track_against(tf, None)
    assert (d.code, d.severity) == ("no-keyset", "warning")


def test_smooth_types():
    tf = parse_track("fps 24\nbegin keytrack a\n\tevent 1 k bouncy 1\n\tevent 2 k\nend\n")
    [d] = only(tf.diagnostics, "bad-smooth")
    assert (d.severity, d.line, d.column) == ("error", 3, 12)
    assert only(tf.diagnostics, "missing-smooth")[0].severity == "warning"


def test_two_events_on_one_frame():
    tf = parse_track("fps 24\nbegin keytrack a\n\tevent 1 k flat 1\n\tevent 1.0 j flat 1\nend\n")
    [d] = only(tf.diagnostics, "duplicate-frame")
    assert (d.severity, d.line) == ("error", 4) and "lines 3 and 4" in d.message


def test_unsorted_events_are_sorted_in_the_view_and_warned():
    tf = parse_track("fps 24\nbegin keytrack a\n\tevent 5 k flat 1\n\tevent 1 j flat 1\nend\n")
    assert only(tf.diagnostics, "events-unsorted")[0].severity == "warning"
    assert tf.keytrack("a").frames == [1, 5]


@pytest.mark.parametrize("mark", ["ab", "\u0301", "\u00ad", "\u200b"])
def test_marks_are_one_printable_character(mark):
    tf = parse_track(f"fps 24\nbegin marktrack\n\tmark 1 {mark}\n\tmark 2 a\nend\n")
    [d] = only(tf.diagnostics, "bad-mark")
    assert (d.severity, d.line, d.column) == ("error", 3, 9)
    assert [m.char for m in tf.marks] == ["a"]


def test_a_space_mark_is_reported():
    tf = parse_track("fps 24\nbegin marktrack\n\tmark 1  \nend\n")
    assert "space" in only(tf.diagnostics, "bad-arguments")[0].message


def test_control_characters_anywhere():
    tf = parse_track("fps 24\x07\nbegin keytrack a\n\tevent 1 k\x1b[2J flat 1\nend\n")
    found = only(tf.diagnostics, "control-character")
    assert [(d.line, d.column) for d in found] == [(1, 7), (3, 11)]
    assert all("\x1b" not in d.message for d in tf.diagnostics)


def test_unbalanced_begin_end_names_both_lines():
    tf = parse_track("fps 24\nbegin keytrack a\n\tevent 1 k flat 1\nend marktrack\n")
    [d] = only(tf.diagnostics, "end-mismatch")
    assert "line 2" in d.message and "line 4" in d.message
    assert tf.keytrack("a").frames == [1]


@pytest.mark.parametrize("name", ["../a.wav", "/etc/passwd", "a/../../b", "..\\x", "C:x", "~/a"])
def test_names_that_would_leave_the_project(name):
    tf = parse_track(f"sound {name}\nfps 24\n")
    [d] = only(tf.diagnostics, "name-escapes-project")
    assert (d.severity, d.line, d.column) == ("error", 1, 7)
    assert tf.sound is None
    ks = parse_keyset(f"wire {name} 0\nbegin keyset a\n\tkey k 1 {name}\nend\n")
    assert len(only(ks.diagnostics, "name-escapes-project")) == 2
    assert ks.sets["a"].keys[0].image is None


def test_fps_rules():
    assert only(parse_track("fps 0\n").diagnostics, "bad-fps")[0].severity == "error"
    assert only(parse_track("sound a\n").diagnostics, "missing-fps")[0].severity == "warning"
    tf = parse_track("fps 24\nfps 30\n")
    assert only(tf.diagnostics, "duplicate-statement")[0].line == 2 and tf.fps == 24


def test_unknown_content_is_kept_and_warned():
    text = "fps 24\nlyrics la la\nbegin camera\n\tzoom 2\nend\n"
    tf = parse_track(text)
    assert set(codes(tf.diagnostics)) == {"unknown-statement", "unknown-block"}
    assert all(d.severity == "warning" for d in tf.diagnostics)


def test_duplicate_keytrack_and_marktrack():
    tf = parse_track(
        "fps 24\nbegin keytrack a\nend\nbegin keytrack a\nend\n"
        "begin marktrack\nend\nbegin marktrack\nend\n"
    )
    assert only(tf.diagnostics, "duplicate-keytrack")[0].line == 4
    assert only(tf.diagnostics, "duplicate-marktrack")[0].line == 8


def test_recognizer_link_to_a_missing_key():
    ks = parse_keyset(
        KS + "begin recognizer volume\n\tset threshold 0.4\n\tlink extreme head nope\nend\n"
    )
    from soundsync_tui.model.validate import check_keyset_links

    [d] = check_keyset_links(ks)
    assert (d.code, d.line) == ("recognizer-link", 12)
    assert ks.recognizer("volume").settings == {"threshold": "0.4"}


def test_one_pass_reports_every_problem():
    tf = parse_track(
        "fps x\nbegin keytrack a\n\tevent 1 k bad 1\n\tevent y k flat 1\n"
        "\tevent 3 k flat 1\nend\nbegin marktrack\n\tmark 1 ab\nend\n"
    )
    assert [(d.line, d.code) for d in tf.diagnostics if d.code != "missing-fps"] == [
        (1, "bad-number"),
        (3, "bad-smooth"),
        (4, "bad-number"),
        (8, "bad-mark"),
    ]
    assert tf.keytrack("a").frames == [1, 3]


def test_every_code_is_documented():
    from soundsync_tui.model.diagnostics import CODES

    tf = parse_track("fps x\nfps 0\n\x01\nend\nbegin\nend\n" + "begin a\n" * 70 + "ab\r")
    for d in tf.diagnostics:
        assert d.code in CODES


def test_fresh_diagnostics_follow_the_edits():
    from soundsync_tui.model import DeleteEvents, History, InsertMark
    from soundsync_tui.model.validate import fresh_diagnostics

    tf = parse_track(
        "fps 24\nbegin keytrack a\n\tevent 1 k flat 1\n\tevent 1 j flat 1\n"
        "\tevent 4 k bouncy 1\nend\n"
    )
    assert [(d.code, d.line) for d in tf.diagnostics] == [("duplicate-frame", 4), ("bad-smooth", 5)]
    kt = tf.keytrack("a")
    History().do(DeleteEvents(tf, "a", [kt.events[1]]))
    History().do(InsertMark(tf, 2, "x"))  # a marktrack block above the keytrack
    assert [(d.code, d.line) for d in fresh_diagnostics(tf)] == [("bad-smooth", 9)]
    assert [(d.code, d.line) for d in tf.diagnostics] == [("duplicate-frame", 4), ("bad-smooth", 5)]
