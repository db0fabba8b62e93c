"""SetRecognizerConfig: new ``set`` lines join the sets, new ``link`` lines the links;
existing lines keep their place and bytes; undo restores the file byte for byte."""

from __future__ import annotations

from soundsync_tui.model import History, Link, SetRecognizerConfig, dump, parse_keyset, parse_track

HEAD = "wire w 0\n\nbegin keyset head\n\tkey open 0 a\n\tkey wide 1 b\nend\n\n"
BLOCK = (
    "begin recognizer volume\n"
    "\t# tuned for the frog\n"
    "\tset half_db  -30\n"
    "\tset min_hold 3\n"
    "\tlink closed head open\n"
    "\tlink half   head wide\n"
    "end\n"
)
OLD_LINKS = [Link("closed", "head", "open"), Link("half", "head", "wide")]
OLD_SETTINGS = {"half_db": "-30", "min_hold": "3"}


def run(text, settings, links, path="k.keyset", parse=parse_keyset):
    f = parse(text, path)
    history = History()
    history.do(SetRecognizerConfig(f, "volume", settings, links))
    after = dump(f.doc)
    history.undo()
    assert dump(f.doc) == text  # undo restores every byte
    history.redo()
    assert dump(f.doc) == after
    return after, f


def test_a_new_set_goes_after_the_last_set_not_after_the_links():
    text = HEAD + BLOCK
    after, ks = run(text, {**OLD_SETTINGS, "extreme_db": "-8"}, OLD_LINKS)
    assert after == HEAD + (
        "begin recognizer volume\n"
        "\t# tuned for the frog\n"
        "\tset half_db  -30\n"
        "\tset min_hold 3\n"
        "\tset extreme_db -8\n"
        "\tlink closed head open\n"
        "\tlink half   head wide\n"
        "end\n"
    )
    assert ks.recognizer("volume").settings == {**OLD_SETTINGS, "extreme_db": "-8"}


def test_a_new_set_named_first_still_goes_after_the_sets():
    text = HEAD + BLOCK
    after, _ = run(text, {"extreme_db": "-8", **OLD_SETTINGS}, OLD_LINKS)
    assert after.splitlines()[-5:-1] == [
        "\tset min_hold 3",
        "\tset extreme_db -8",
        "\tlink closed head open",
        "\tlink half   head wide",
    ]


def test_a_new_link_goes_after_the_last_link_and_several_keep_their_order():
    text = HEAD + BLOCK
    links = [Link("extreme", "head", "wide"), *OLD_LINKS, Link("other", "head", "open")]
    after, ks = run(text, {**OLD_SETTINGS, "a": "1", "b": "2"}, links)
    assert after == HEAD + (
        "begin recognizer volume\n"
        "\t# tuned for the frog\n"
        "\tset half_db  -30\n"
        "\tset min_hold 3\n"
        "\tset a 1\n"
        "\tset b 2\n"
        "\tlink closed head open\n"
        "\tlink half   head wide\n"
        "\tlink extreme head wide\n"
        "\tlink other head open\n"
        "end\n"
    )
    assert {lk.target for lk in ks.recognizer("volume").links} == {
        "closed",
        "half",
        "extreme",
        "other",
    }


def test_without_sets_a_new_set_goes_before_the_first_link():
    text = HEAD + "begin recognizer volume\n\tlink closed head open\nend\n"
    after, _ = run(text, {"half_db": "-20"}, OLD_LINKS[:1])
    assert after == HEAD + (
        "begin recognizer volume\n\tset half_db -20\n\tlink closed head open\nend\n"
    )


def test_without_links_a_new_link_goes_after_the_sets():
    text = HEAD + "begin recognizer volume\n\tset half_db -20\n\t# end of settings\nend\n"
    after, _ = run(text, {"half_db": "-20"}, OLD_LINKS[:1])
    assert after == HEAD + (
        "begin recognizer volume\n\tset half_db -20\n\tlink closed head open\n"
        "\t# end of settings\nend\n"
    )


def test_changed_values_rewrite_only_their_own_line_and_removed_lines_go():
    text = HEAD + BLOCK
    after, _ = run(
        text, {"half_db": "-25", "min_hold": "3", "new": "x"}, [Link("half", "head", "open")]
    )
    assert after == HEAD + (
        "begin recognizer volume\n"
        "\t# tuned for the frog\n"
        "\tset half_db  -25\n"
        "\tset min_hold 3\n"
        "\tset new x\n"
        "\tlink half   head open\n"
        "end\n"
    )


def test_nothing_changed_leaves_the_bytes_alone():
    text = HEAD + BLOCK.replace("\n", "\r\n")
    after, _ = run(text, OLD_SETTINGS, OLD_LINKS)
    assert after == text


def test_crlf_file_new_lines_follow_its_style():
    text = (HEAD + BLOCK).replace("\n", "\r\n")
    after, _ = run(text, {**OLD_SETTINGS, "z": "1"}, [*OLD_LINKS, Link("x", "head", "open")])
    lines = after.split("\r\n")
    assert "\n" not in after.replace("\r\n", "")
    assert lines[-7:-2] == [
        "\tset min_hold 3",
        "\tset z 1",
        "\tlink closed head open",
        "\tlink half   head wide",
        "\tlink x head open",
    ]


def test_a_new_block_lists_sets_then_links():
    text = HEAD.rstrip("\n") + "\n"
    after, _ = run(text, {"a": "1", "b": "2"}, OLD_LINKS)
    assert after.endswith(
        "\nbegin recognizer volume\n\tset a 1\n\tset b 2\n"
        "\tlink closed head open\n\tlink half head wide\nend\n"
    )


def test_the_same_in_a_track_file():
    text = (
        "fps 24\n\nbegin recognizer volume\n    set half_db -30\n    link closed head open\nend\n"
    )
    after, _ = run(
        text,
        {"half_db": "-30", "min_hold": "2"},
        [*OLD_LINKS[:1], Link("half", "head", "wide")],
        "t.track",
        parse_track,
    )
    assert after == (
        "fps 24\n\nbegin recognizer volume\n    set half_db -30\n"
        "    set min_hold 2\n    link closed head open\n"
        "    link half head wide\nend\n"
    )
