"""A track saved as UTF-16 or UTF-32 (with or without a byte order mark) gets
one diagnostic naming the file and the encoding from every command, is never
rewritten, and the editor refuses it in one line (issue #10, item 8)."""

import pytest

from soundsync_tui.cli import main
from soundsync_tui.loading import LoadError, load_session

TRACK = "fps 24\nbegin keytrack a\n\tevent 1 closed flat 1.0\n\tevent 9 open flat 0.5\nend\n"
ENCODINGS = [
    ("utf-16", "UTF-16"),  # a byte order mark, little-endian
    ("utf-16-be-bom", "UTF-16"),
    ("utf-16-le", "UTF-16"),  # no byte order mark
    ("utf-32", "UTF-32"),
    ("utf-32-be-bom", "UTF-32"),
]


def _encode(encoding: str) -> bytes:
    if encoding.endswith("-bom"):
        return ("\ufeff" + TRACK).encode(encoding.removesuffix("-bom"))
    return TRACK.encode(encoding)


@pytest.fixture(params=ENCODINGS, ids=[e for e, _ in ENCODINGS])
def wide(request, tmp_path):
    encoding, name = request.param
    path = tmp_path / "wide.track"
    path.write_bytes(_encode(encoding))
    return path, f"{name} text; save it as UTF-8"


def test_check_gives_one_diagnostic_naming_the_file(wide, capsys):
    path, reason = wide
    assert main(["check", str(path)]) == 1
    out = capsys.readouterr().out.strip().splitlines()
    assert out == [f"{path}:1:1: error: {path}: {reason} [unreadable-file]"]


@pytest.mark.parametrize(
    "argv",
    [
        ["info", "{p}"],
        ["fmt", "{p}"],
        ["fmt", "--write", "{p}"],
        ["event", "add", "{p}", "a", "5", "closed"],
        ["mark", "add", "{p}", "3", "a"],
    ],
    ids=["info", "fmt", "fmt-write", "event-add", "mark-add"],
)
def test_commands_refuse_it_in_one_line_and_leave_it_alone(wide, capsys, argv):
    path, reason = wide
    before = path.read_bytes()
    assert main([a.format(p=path) for a in argv]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.strip().splitlines() == [
        f"soundsync-tui {' '.join(argv[:2]) if argv[0] in ('event', 'mark') else argv[0]}: "
        f"error: {path}: {reason}"
    ]
    assert path.read_bytes() == before


def test_a_wide_keyset_given_to_check_is_named_once(wide, tmp_path, capsys):
    path, reason = wide
    good = tmp_path / "good.track"
    good.write_text(TRACK)
    assert main(["check", "--keyset", str(path), str(good)]) == 2
    err = capsys.readouterr().err
    assert f"--keyset {path}: {reason}" in err
    assert str(good) not in err


def test_the_editor_refuses_it_in_one_line(wide):
    path, reason = wide
    with pytest.raises(LoadError) as info:
        load_session([str(path), "--no-audio"])
    assert str(info.value).startswith(f"{path}: {reason}")
    assert "\n" not in str(info.value)
    assert sorted(p.name for p in path.parent.iterdir()) == ["wide.track"]
