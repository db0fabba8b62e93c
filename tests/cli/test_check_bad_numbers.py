"""``check`` reports every number outside the accepted ranges with its line and
column (and no spurious "no 'fps' line")."""

import pytest

from soundsync_tui.cli import main

CASES = [
    ("fps 0\n", 1, 5, "bad-fps"),
    ("fps -24\n", 1, 5, "bad-fps"),
    ("fps 1e300\n", 1, 5, "bad-fps"),
    ("fps 1e-300\n", 1, 5, "bad-fps"),
    ("fps 1001\n", 1, 5, "bad-fps"),
    ("fps 24\nbegin keytrack a\n\tevent 1e15 closed flat 1.0\nend\n", 3, 8, "frame-out-of-range"),
    ("fps 24\nbegin keytrack a\n\tevent -3e6 closed flat 1.0\nend\n", 3, 8, "frame-out-of-range"),
    ("fps 24\nbegin marktrack\n\tmark 1e300 a\nend\n", 3, 7, "frame-out-of-range"),
    ("fps 24\nbegin keytrack a\n\tevent 1 closed flat 1e300\nend\n", 3, 22, "value-out-of-range"),
    ("fps 24\nbegin keytrack a\n\tevent 1 closed flat -2e6\nend\n", 3, 22, "value-out-of-range"),
    # an event past 24 hours at 1 fps (86400) though within 24 hours at 30
    ("fps 1\nbegin keytrack a\n  event 90000 closed flat 1.0\nend\n", 3, 9, "frame-out-of-range"),
]


@pytest.mark.parametrize(("text", "line", "column", "code"), CASES)
def test_check_reports_out_of_range_numbers(tmp_path, capsys, text, line, column, code):
    path = tmp_path / "t.track"
    path.write_text(text)
    assert main(["check", str(path)]) == 1
    out = capsys.readouterr().out
    assert f"{path}:{line}:{column}: error:" in out and f"[{code}]" in out
    assert "missing-fps" not in out


def test_numbers_at_the_limits_pass(tmp_path, capsys):
    path = tmp_path / "t.track"
    path.write_text(
        "fps 1000\nbegin keytrack a\n\tevent 0 x flat -1e6\n\tevent 86400000 x flat 1e6\nend\n"
        "begin marktrack\n\tmark 86400000 a\nend\n"
    )
    main(["check", str(path)])
    out = capsys.readouterr().out
    assert "error" not in out


def test_out_of_range_items_are_not_loaded():
    from soundsync_tui.model.track import parse_track

    tf = parse_track(
        "fps 24\nbegin keytrack a\n\tevent 1 x flat 1\n\tevent 1e15 x flat 1\n"
        "\tevent 2 x flat 1e300\nend\nbegin marktrack\n\tmark 1e300 a\n\tmark 3 b\nend\n"
    )
    assert tf.keytrack("a").frames == [1.0]
    assert [e.frame for e in tf.keytrack("a").events] == [1.0]
    assert tf.mark_frames == [3.0] and [m.char for m in tf.marks] == ["b"]
    assert tf.fps == 24
    bad = parse_track("fps 1e-300\n")
    assert bad.fps == 30 and bad.fps_line is None


@pytest.mark.parametrize("line", ["fps 0", "fps -24", "fps 1e300", "fps", "fps 1e400", "fps x"])
def test_changing_fps_rewrites_an_unusable_fps_line(line):
    from soundsync_tui.model.edits import ChangeFps
    from soundsync_tui.model.track import parse_track

    tf = parse_track(f"sound a.wav\n{line}\n")
    ChangeFps(tf, 25).apply()
    text = tf.doc.dump()
    assert text == "sound a.wav\nfps 25\n"
    again = parse_track(text)
    assert again.fps == 25 and not [d for d in again.diagnostics if d.code != "sound-not-found"]
