"""``looks_like_keyset`` (in ``model.sniff``, the one file-kind rule) reads the
head of a file as the model reads lines: comments (a line whose first non-blank character is ``#``, FORMAT-NOTES §3) do
not count, CRLF and a UTF-8 byte order mark are accepted, and the parsed file
agrees with the guess."""

from __future__ import annotations

import pytest

from soundsync_tui.model import parse_keyset, parse_track
from soundsync_tui.model.sniff import HEAD_BYTES, looks_like_keyset

TRACK = (
    "# begin keyset mouth\n"
    "  # begin shapeset brow browCtl ty\n"
    "\t#wire old 0\n"
    "fps 24\n"
    "\n"
    "begin keytrack head\n"
    "    event 0 open flat 1.0\n"
    "end\n"
)
KEYSET_AFTER_COMMENTS = (
    "# a keyset for the frog\n"
    "#\n"
    "   # begin keytrack head (notes)\n"
    "\n"
    "begin keyset head\n"
    "    key open 0 open.png\n"
    "end\n"
)
WIRE_AFTER_COMMENTS = "# the frog's keysets\n\nwire w 0\n"


def test_a_track_with_begin_keyset_in_comments_is_a_track():
    data = TRACK.encode()
    assert not looks_like_keyset(data)
    tf = parse_track(TRACK, "t.track")
    assert [kt.name for kt in tf.keytracks] == ["head"]
    assert tf.fps == 24


def test_a_keyset_whose_block_comes_after_comments_is_a_keyset():
    assert looks_like_keyset(KEYSET_AFTER_COMMENTS.encode())
    assert list(parse_keyset(KEYSET_AFTER_COMMENTS, "k.keyset").sets) == ["head"]


def test_a_wire_line_after_comments_is_a_keyset():
    assert looks_like_keyset(WIRE_AFTER_COMMENTS.encode())
    assert parse_keyset(WIRE_AFTER_COMMENTS, "k.keyset").wire.name == "w"


@pytest.mark.parametrize(
    "text, keyset",
    [
        (TRACK, False),
        (KEYSET_AFTER_COMMENTS, True),
        (WIRE_AFTER_COMMENTS, True),
    ],
    ids=["track", "keyset", "wire"],
)
@pytest.mark.parametrize("bom", [b"", b"\xef\xbb\xbf"], ids=["no-bom", "bom"])
@pytest.mark.parametrize("eol", ["\n", "\r\n"], ids=["lf", "crlf"])
def test_line_endings_and_byte_order_mark(text, keyset, bom, eol):
    data = bom + text.replace("\n", eol).encode()
    assert looks_like_keyset(data) is keyset
    # the model reads the same file the same way
    if keyset:
        ks = parse_keyset(data, "k.keyset")
        assert ks.sets or ks.wire is not None
    else:
        assert [kt.name for kt in parse_track(data, "t.track").keytracks] == ["head"]


def test_a_bom_before_wire_is_a_keyset():
    assert looks_like_keyset(b"\xef\xbb\xbfwire w 0\r\nbegin keytrack head\r\nend\r\n")


@pytest.mark.parametrize(
    "line",
    [
        "begin\tkeyset head",
        "   begin   keyset head",
        "begin shapeset brow browCtl ty",
        "begin keyset",
    ],
)
def test_begin_keyset_lines_spelled_with_blanks(line):
    assert looks_like_keyset(f"fps 24\n{line}\nend\n".encode())


@pytest.mark.parametrize(
    "line",
    [
        "begin keytrack keyset",  # a keytrack named 'keyset'
        "begin keysets head",  # another word
        "begin #keyset",  # not a comment after a token, just a token
        "mark 3 # begin keyset head",
        "\x0cbegin keyset head",  # a form feed is not a blank (FORMAT-NOTES §1)
    ],
)
def test_lines_that_do_not_begin_a_keyset(line):
    assert not looks_like_keyset(f"fps 24\n{line}\nend\n".encode())


@pytest.mark.parametrize("first", ["wirefile w 0", "fps 24\nwire w 0", "# wire w 0"])
def test_wire_counts_as_the_first_statement_only(first):
    assert not looks_like_keyset(f"{first}\nbegin keytrack head\nend\n".encode())


def test_only_the_head_is_read_and_a_cut_line_is_left_out():
    filler = ("# " + "x" * 60 + "\n") * ((HEAD_BYTES - 20) // 63)
    # 'begin keyset head' starts before the 4 KB mark and ends after it: it is
    # not seen, whether the whole file or only its head is given
    pad = "#" * (HEAD_BYTES - len(filler) - len("begin keyset") - 1) + "\n"
    data = (filler + pad + "begin keyset head\nend\n").encode()
    assert data[:HEAD_BYTES].endswith(b"begin keyset")
    assert not looks_like_keyset(data)
    assert not looks_like_keyset(data[:HEAD_BYTES])
    # a whole line inside the head counts
    early = (filler + "begin keyset head\n" + "# " * 4000 + "\n").encode()
    assert looks_like_keyset(early)
    assert looks_like_keyset(early[:HEAD_BYTES])
    # past the head nothing counts
    late = (filler * 3 + "begin keyset head\nend\n").encode()
    assert not looks_like_keyset(late)


@pytest.mark.parametrize(
    "data",
    [b"", b"\n\n", b"# only a comment\n", b"\xef\xbb\xbf", b"\xff\xfe\x00begin", b"begin", b"wire"],
)
def test_odd_heads_never_raise(data):
    assert looks_like_keyset(data) is (data == b"wire")
