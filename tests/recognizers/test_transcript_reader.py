"""One transcript reader (recognizers/transcript.py) for the command line and
the editor: the file's own text, its words on one line, handed to the
recognizer raw (escaped only where it is shown), and one set of messages: the
file and why, with the line and column of a byte that is not UTF-8."""

from __future__ import annotations

import pytest

from soundsync_tui.commands.recognize import _text_for
from soundsync_tui.recognizers import batch
from soundsync_tui.recognizers.base import RecognizerError
from soundsync_tui.recognizers.transcript import TranscriptError, beside, read_transcript

RAW = b"\xef\xbb\xbf  Ribbit.\r\n I am\tthe \x1b]2;frog\x07 \xc2\xa0sing\n"
WORDS = "Ribbit. I am the \x1b]2;frog\x07 sing"  # raw: the escape and its BEL kept


def test_the_words_on_one_line_as_the_file_has_them(tmp_path):
    p = tmp_path / "t.txt"
    p.write_bytes(RAW)
    assert read_transcript(p) == WORDS  # the BOM dropped, NBSP a space like any other
    assert read_transcript(p, longest=14) == "Ribbit. I"  # the first 14 characters
    # a cut read that ends inside a character is not taken for a bad byte
    p.write_bytes("é".encode() * 10)
    assert read_transcript(p, longest=3) == "ééé"


@pytest.mark.parametrize(
    "data, message",
    [
        (
            b"one\ntwo \xff\xfe three\n",
            "t.txt:2:5: bytes that are not UTF-8 (ff); save it as UTF-8",
        ),
        ("é\x1b ".encode() + b"\xff", "t.txt:1:4: bytes that are not UTF-8 (ff)"),
        (b"RIFF\0\0\0\0WAVE", "t.txt is not a text file"),
    ],
)
def test_what_is_not_a_transcript_is_named_with_its_place(tmp_path, data, message):
    p = tmp_path / "t.txt"
    p.write_bytes(data)
    with pytest.raises(TranscriptError) as got:
        read_transcript(p, name="t.txt")
    assert message in str(got.value)


def test_the_message_escapes_the_name_and_says_why_it_cannot_be_read(tmp_path):
    with pytest.raises(TranscriptError, match=r"^cannot read gone\\x1b\.txt: No such file"):
        read_transcript(tmp_path / "gone\x1b.txt", name="gone\x1b.txt")


def test_the_command_line_looks_for_sound_stem_txt(tmp_path):
    sound = tmp_path / "a.wav"
    assert _text_for(sound, None, False) is None
    beside(sound).write_text("hello\n")
    assert _text_for(sound, None, False) == str(tmp_path / "a.txt")
    assert _text_for(sound, str(tmp_path), True) == str(tmp_path / "a.txt")


class _Stop(RecognizerError):
    pass


def _run_with(monkeypatch, tmp_path, data):
    """batch's run of one sound with ``data`` as its transcript: the text the
    request got (the run stops there) and the outcome's line."""
    from soundsync_tui.recognizers import request

    got = []

    class Captured:
        def __init__(self, *args):
            got.append(args[6])

        def plan(self):
            raise _Stop("stopped by the test")

    monkeypatch.setattr(request, "Request", Captured)
    text = tmp_path / "a.txt"
    text.write_bytes(data)
    job = batch.BatchJob(str(tmp_path / "a.wav"), str(tmp_path / "a.track"), str(text), "dialog")
    return got, batch._run(job).line


def test_the_command_line_hands_the_raw_text_to_the_recognizer(monkeypatch, tmp_path):
    got, line = _run_with(monkeypatch, tmp_path, RAW)
    assert got == [WORDS] and "stopped by the test" in line


def test_the_command_line_names_a_bad_byte_by_line_and_column(monkeypatch, tmp_path):
    got, line = _run_with(monkeypatch, tmp_path, b"one\ntwo \xff three\n")
    assert got == []  # nothing was run
    sound = tmp_path / "a.wav"
    assert line == (
        f"{sound}: error: {tmp_path / 'a.txt'}:2:5: bytes that are not UTF-8 (ff); save it as UTF-8"
    )
