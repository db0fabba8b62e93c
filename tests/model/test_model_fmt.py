"""The canonical layout (``fmt``)."""

from __future__ import annotations

from soundsync_tui.model.blockparse import parse
from soundsync_tui.model.fmt import format_bytes, format_text


def test_canonical_layout():
    text = (
        "\n\n  wire  w\t0   \r\n\r\n\r\n\r\n begin keyset head  \r\n      key a 1 a.1\r\n"
        "   #   a   comment  \r\n  begin inner\r\n x 1\r\n  end\r\nend keyset head\r\n\r\n"
    )
    assert format_text(parse(text)) == (
        "wire w 0\r\n\r\nbegin keyset head\r\n\tkey a 1 a.1\r\n\t#   a   comment\r\n"
        "\tbegin inner\r\n\t\tx 1\r\n\tend\r\nend keyset head\r\n"
    )


def test_events_are_sorted_and_other_lines_stay():
    text = (
        "begin keytrack a\n\tevent 9 k flat 1\n\t# keep\n\tevent 2 k flat 1\n"
        "\tevent 5 k flat 1\n\tevent 2 j flat 1\nend\n"
    )
    assert format_text(parse(text)) == (
        "begin keytrack a\n\tevent 2 k flat 1\n\t# keep\n\tevent 2 j flat 1\n"
        "\tevent 5 k flat 1\n\tevent 9 k flat 1\nend\n"
    )


def test_final_newline_and_lone_cr_and_bytes():
    assert format_text(parse("fps 24")) == "fps 24\n"
    assert format_text(parse("fps 24\r\nsound a\r")) == "fps 24\r\nsound a\r\n"
    assert format_bytes(b"sound \xff.wav  \n\n") == b"sound \xff.wav\n"
    assert format_text(parse("")) == ""
    assert format_text(parse("\n\n")) == ""


def test_bom_is_kept():
    assert format_text(parse("\ufeff fps 24\n")) == "\ufefffps 24\n"
