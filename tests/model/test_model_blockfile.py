"""The lossless tree: byte-exact round trips, structure, limits and styles."""

from __future__ import annotations

import time

import pytest

from soundsync_tui.model.blockfile import (
    BEGIN,
    BLANK,
    COMMENT,
    END,
    MAX_DEPTH,
    STATEMENT,
    Block,
    Line,
    block_style,
    dump,
    dump_bytes,
)
from soundsync_tui.model.blockparse import parse

MANUAL_KEYSET = """wire mywirefile 0

begin keyset head
        key open 0 frog.0
        key closed 10 frog.10
        key wide 20 frog.20
        key open2 30 frog.30
        key croak 40 frog.40
end keyset head

begin keyset foot
        key stomp 60 stomp.60
        key lift 70 stomp.70
end keyset foot
"""

CORPUS = [
    MANUAL_KEYSET,
    MANUAL_KEYSET.replace("\n", "\r\n"),
    MANUAL_KEYSET.rstrip("\n"),
    "wire w 0\r\nbegin keyset a\n\tkey k 1 i\r\nend\n",  # mixed endings
    "  wire \t w\t\t0   \n\n\n\tbegin   keyset  a \n key  k 1   i\t\nend\t keyset a\n",
    "# a comment\n   # indented comment\nwire w 0 # not a comment\n\n",
    "begin futurething x y\n\tbegin deeper\n\t\twhatever 1 2 3\n\tend\nend\nunknown stmt\n",
    "fps 24\nbegin keytrack head\n\tevent 1 open flat 1.0\n",  # unclosed
    "end\nend keyset x\n",  # unmatched
    "",
    "\n",
    "\n\n\n",
    "\r\n",
    "no newline",
    "trailing cr\r",
    "a\rb\n",
    "\ufeffwire w 0\n",
    "tab\tseparated\ttokens\n",
    "begin\nend\n",
    "begin a\nend b\n",
]


@pytest.mark.parametrize("text", CORPUS)
def test_round_trip_text(text):
    assert dump(parse(text)) == text


@pytest.mark.parametrize("text", CORPUS)
def test_round_trip_bytes(text):
    data = text.encode("utf-8")
    assert dump_bytes(parse(data)) == data


def test_invalid_utf8_is_kept_and_reported_with_its_place():
    data = b"wire w 0\nbegin keyset a\n\tkey k 1 fr\xffog.0\nend\n"
    doc = parse(data, "x.keyset")
    assert dump_bytes(doc) == data
    [d] = doc.diagnostics
    assert (d.code, d.severity, d.line, d.column) == ("invalid-utf8", "warning", 3, 12)
    assert "ff" in d.message


def test_structure_of_the_manual_example():
    doc = parse(MANUAL_KEYSET)
    blocks = [n for n in doc.children if isinstance(n, Block)]
    assert [b.words for b in blocks] == [["keyset", "head"], ["keyset", "foot"]]
    assert [c.tokens[1] for c in blocks[0].children] == ["open", "closed", "wide", "open2", "croak"]
    assert blocks[0].end.tokens == ["end", "keyset", "head"]
    assert doc.diagnostics == []
    assert [line.lineno for line in doc.lines()] == list(range(1, 15))


def test_line_kinds():
    doc = parse("\n# c\nx 1\nbegin b\nend\n")
    assert [line.kind for line in doc.lines()] == [BLANK, COMMENT, STATEMENT, BEGIN, END]


def test_end_repeating_other_words_is_an_error_naming_both_lines():
    doc = parse("begin keyset head\n\tkey a 1 i\nend keyset foot\n")
    [d] = doc.diagnostics
    assert d.code == "end-mismatch" and d.line == 3
    assert "line 3" in d.message and "line 1" in d.message
    assert dump(doc) == "begin keyset head\n\tkey a 1 i\nend keyset foot\n"


def test_end_naming_an_outer_block_closes_the_inner_ones():
    text = "begin a\nbegin b\nx\nend a\nafter\n"
    doc = parse(text)
    assert [d.code for d in doc.diagnostics] == ["unclosed-block"]
    assert doc.diagnostics[0].line == 2 and "line 4" in doc.diagnostics[0].message
    outer = doc.children[0]
    assert outer.end.lineno == 4 and doc.children[1].tokens == ["after"]
    assert dump(doc) == text


def test_unclosed_and_unmatched_blocks_are_reported():
    doc = parse("end\nbegin keytrack a\n\tevent 1 k flat 1\n")
    codes = {d.code: d for d in doc.diagnostics}
    assert codes["unmatched-end"].line == 1
    assert codes["unclosed-block"].line == 2 and "line 3" in codes["unclosed-block"].message


def test_begin_without_name():
    assert [d.code for d in parse("begin\nend\n").diagnostics] == ["block-without-name"]


def test_lone_carriage_return_on_the_last_line():
    doc = parse("fps 24\r\nend keyset\r")
    last = list(doc.lines())[-1]
    assert last.tokens == ["end", "keyset"] and last.eol == "\r"
    assert [d.code for d in doc.diagnostics] == ["unmatched-end", "lone-carriage-return"]
    assert dump(doc) == "fps 24\r\nend keyset\r"


def test_carriage_return_inside_a_line_is_a_control_character():
    doc = parse("fps\r24\n")
    [d] = doc.diagnostics
    assert (d.code, d.line, d.column) == ("control-character", 1, 4)


@pytest.mark.parametrize("ch", ["\x00", "\x1b", "\x7f", "\x85", "\u202e", "\u200b", "\x0c"])
def test_control_characters_are_errors_with_their_column(ch):
    doc = parse(f"fps 24\nsound a{ch}b\n")
    [d] = doc.diagnostics
    assert (d.code, d.severity, d.line, d.column) == ("control-character", "error", 2, 8)
    assert ch not in d.message


def test_depth_limit_is_a_clear_error_and_the_file_round_trips():
    text = "begin a\n" * (MAX_DEPTH + 5) + "x 1\n" + "end\n" * (MAX_DEPTH + 5)
    doc = parse(text)
    assert [d.code for d in doc.diagnostics] == ["nesting-too-deep"]
    assert doc.diagnostics[0].line == MAX_DEPTH + 1
    assert dump(doc) == text


def test_hundred_thousand_nested_begins_do_not_recurse_or_hang():
    n = 100_000
    text = "begin a\n" * n
    t0 = time.perf_counter()
    doc = parse(text)
    assert dump(doc) == text
    assert time.perf_counter() - t0 < 30  # a hang guard, not a benchmark
    codes = [d.code for d in doc.diagnostics]
    assert "nesting-too-deep" in codes
    # unclosed blocks are listed up to the cap, and the rest are counted
    assert len(doc.diagnostics) < 300
    balanced = "begin a\n" * n + "end\n" * n
    assert dump(parse(balanced)) == balanced


def test_ten_megabyte_line():
    text = "sound " + "x" * 10_000_000 + "\n"
    doc = parse(text)
    assert dump(doc) == text and doc.children[0].tokens[0] == "sound"


def test_reporter_caps_each_code_and_says_how_many_more():
    text = "".join(f"x\x01{i}\n" for i in range(500))
    doc = parse(text)
    ctrl = [d for d in doc.diagnostics if d.code == "control-character"]
    [more] = [d for d in doc.diagnostics if d.code == "too-many-diagnostics"]
    assert len(ctrl) == 200
    assert "300 more" in more.message and more.line == 201 and more.severity == "error"


def test_tokens_split_on_spaces_and_tabs_only():
    doc = parse("key\u00a0a 1\tb\n")  # a no-break space is part of a token
    assert doc.children[0].tokens == ["key\u00a0a", "1", "b"]


def test_with_token_keeps_spacing():
    line = Line("\t event  12\t open flat   1.0  ")
    assert line.with_token(1, "13") == "\t event  13\t open flat   1.0  "
    assert line.with_token(4, "0.5") == "\t event  12\t open flat   0.5  "
    with pytest.raises(IndexError):
        line.with_token(5, "x")


def test_with_tokens_from_keeps_spacing_and_adds_with_sep():
    line = Line("\tevent  12\topen ")
    assert line.with_tokens_from(2, ["wide", "flat", "1.0"]) == "\tevent  12\twide flat 1.0 "
    assert line.with_tokens_from(1, ["9"]) == "\tevent  9 "
    assert Line("a b c d").with_tokens_from(1, ["x"], sep="\t") == "a x"
    assert Line("a").with_tokens_from(1, ["x", "y"], sep="\t") == "a\tx\ty"
    assert Line("").with_tokens_from(0, ["x", "y"]) == "x y"


def test_column_of_tokens():
    line = Line("  event\t12  open")
    assert [line.column(i) for i in range(4)] == [3, 9, 13, 17]


def test_style_of_new_lines_follows_siblings_then_the_file():
    doc = parse("begin keytrack a\n    event 1 k flat 1\nend\nbegin keytrack b\nend\n")
    a, b = doc.children[0], doc.children[1]
    assert block_style(doc, a.children, a) == ("    ", " ")
    assert block_style(doc, b.children, b) == ("    ", " ")
    crlf = parse("begin x\r\n\tevent\t1 k flat 1\r\nend\r\n")
    assert crlf.eol() == "\r\n" and crlf.indent_unit() == "\t"
    assert block_style(crlf, crlf.children[0].children, crlf.children[0]) == ("\t", "\t")
    assert parse("begin a\nend a\n").end_style_repeats()
    assert not parse("begin a\nend\n").end_style_repeats()


def test_dump_never_runs_lines_together():
    doc = parse("begin keytrack a\n\tevent 1 k flat 1")  # unclosed, no final newline
    block = doc.children[0]
    block.children.append(Line("\tevent 2 k flat 1", "\n"))
    assert dump(doc) == "begin keytrack a\n\tevent 1 k flat 1\n\tevent 2 k flat 1\n"
    block.children.pop()
    assert dump(doc) == "begin keytrack a\n\tevent 1 k flat 1"


def _tree(nodes) -> list:
    """A parse result as plain data: each line as (raw, eol, words, kind, line
    number), each block as (begin line, children, end line or None)."""

    def line(ln):
        return None if ln is None else (ln.raw, ln.eol, list(ln.tokens), ln.kind, ln.lineno)

    return [
        (line(n.begin), _tree(n.children), line(n.end)) if isinstance(n, Block) else line(n)
        for n in nodes
    ]


def test_many_begin_and_end_words_inside_lines_take_the_regex_scan():
    from soundsync_tui.model.blockparse import _parse_lines, _parse_plain, structural_starts
    from soundsync_tui.model.diagnostics import Reporter

    rows = "".join(f"\tevent {i} bend flat 1.0 endx\n" for i in range(6000))
    text = "fps 24\nbegin keytrack a\n" + rows + "  end\nend\n\tbegin x\nend x"
    starts = structural_starts(text)
    assert [text[s:].split("\n", 1)[0].strip() for s in starts] == [
        "begin keytrack a",
        "end",
        "end",
        "begin x",
        "end x",
    ]
    lazy_rep, eager_rep = Reporter("x"), Reporter("x")
    lazy, eager = _parse_plain(text, lazy_rep), _parse_lines(text, eager_rep, False)
    assert dump(parse(text)) == text
    flat = [(ln.raw, ln.kind, ln.lineno) for ln in parse(text).lines()]
    assert flat[-1] == ("end x", END, 6006) and len(lazy) == len(eager) == 4
    # the regex scan builds the tree the line-by-line parse builds: the same
    # blocks with the same begin and end lines, the same lines with their words,
    # kinds, numbers and line endings, and the same problems reported
    assert _tree(lazy) == _tree(eager)
    assert lazy_rep.items == eager_rep.items
    assert [(d.line, d.code) for d in lazy_rep.items] == [(6004, "unmatched-end")]
    event_rows = [
        (
            f"\tevent {i} bend flat 1.0 endx",
            "\n",
            ["event", str(i), "bend", "flat", "1.0", "endx"],
            STATEMENT,
            3 + i,
        )
        for i in range(6000)
    ]
    assert _tree(lazy) == [
        ("fps 24", "\n", ["fps", "24"], STATEMENT, 1),
        (
            ("begin keytrack a", "\n", ["begin", "keytrack", "a"], BEGIN, 2),
            event_rows,
            ("  end", "\n", ["end"], END, 6003),
        ),
        ("end", "\n", ["end"], END, 6004),  # a stray end: a line of the top level
        (
            ("\tbegin x", "\n", ["begin", "x"], BEGIN, 6005),
            [],
            ("end x", "", ["end", "x"], END, 6006),
        ),
    ]
