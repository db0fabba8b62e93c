import pytest

from soundsync_tui.model import timing


def test_frame_span_covers_the_sound_without_gaps():
    spans = [timing.frame_span(f, 24, 44100) for f in range(100)]
    for (_, end), (start, _) in zip(spans, spans[1:], strict=False):
        assert end == start
    assert spans[0][0] == 0
    assert spans[24][0] == 44100  # frame 24 starts one second in


def test_manual_example_240_frames():
    assert timing.frame_to_seconds(240, 24) == 10
    assert timing.frame_to_seconds(240, 30) == 8


def test_sample_to_frame_inverts_frame_to_sample():
    for f in range(0, 500, 7):
        assert timing.sample_to_frame(timing.frame_to_sample(f, 30, 48000), 30, 48000) == f


def test_timecode_and_parse_round_trip():
    assert timing.timecode(0, 30) == "00:00:00:00"
    assert timing.timecode(30 * 3661 + 29, 30) == "01:01:01:29"
    assert timing.timecode(-1, 24) == "-00:00:00:01"
    for f in (0, 5, 24, 1000, 86399):
        assert timing.parse_time(timing.timecode(f, 24), 24) == f


@pytest.mark.parametrize(
    "text,frame", [("120", 120), ("4:00", 96), ("00:01:00:00", 1440), ("2.5s", 60), ("-3", -3)]
)
def test_parse_time_forms(text, frame):
    assert timing.parse_time(text, 24) == frame


@pytest.mark.parametrize("text", ["", "abc", "1:30", "00:00:00:24", "１２", "1e3"])
def test_parse_time_rejects(text):
    with pytest.raises(ValueError):
        timing.parse_time(text, 24)


def test_check_fps():
    assert timing.check_fps("24") == 24.0
    for bad in (0, -1, float("nan"), float("inf")):
        with pytest.raises(ValueError):
            timing.check_fps(bad)


def test_frames_in_counts_a_partial_last_frame():
    assert timing.frames_in(44100, 24, 44100) == 24
    assert timing.frames_in(44101, 24, 44100) == 25
    assert timing.frames_in(0, 24, 44100) == 0
