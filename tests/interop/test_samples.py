"""Hand-written samples of each format's corners, the round trip import ->
export -> import, the name maps, errors, and the import edit itself."""

import json

import numpy as np
import pytest

from soundsync_tui.cli import main
from soundsync_tui.interop import formats, weights
from soundsync_tui.interop.convert import import_edit
from soundsync_tui.interop.cues import InteropError
from soundsync_tui.interop.maps import NameMap
from soundsync_tui.model.curves import weights_at
from soundsync_tui.model.edits import History
from soundsync_tui.model.track import load_track, parse_track

SAMPLES = {
    # Rhubarb's documentation example (TSV), a closing X row
    "rhubarb.tsv": "0.00\tX\n0.05\tD\n0.27\tC\n0.31\tB\n0.43\tX\n0.47\tB\n0.67\tX\n",
    "rhubarb.json": json.dumps(
        {
            "metadata": {"soundFile": "a.wav", "duration": 0.67},
            "mouthCues": [
                {"start": 0.0, "end": 0.05, "value": "X"},
                {"start": 0.05, "end": 0.27, "value": "D"},
                {"start": 0.27, "end": 0.31, "value": "C"},
                {"start": 0.31, "end": 0.67, "value": "X"},
            ],
        }
    ),  # fmt: skip
    "rhubarb.xml": (
        '<?xml version="1.0" encoding="utf-8"?>\n<rhubarbResult><metadata>'
        "<soundFile>a.wav</soundFile><duration>0.67</duration></metadata><mouthCues>"
        '<mouthCue start="0.00" end="0.05">X</mouthCue>'
        '<mouthCue start="0.05" end="0.27">D</mouthCue>'
        '<mouthCue start="0.27" end="0.67">X</mouthCue></mouthCues></rhubarbResult>\n'
    ),
    # OpenToonz reads switch data without the MohoSwitch1 header too
    "headerless.dat": "1 rest\n4 E\n11 MBP\n12 E\n20 rest\n",
    "moho.dat": "MohoSwitch1\n1 rest\n4 E\n11 MBP\n12 E\n20 rest\n",
    # Audacity: point labels (marks), region labels (cues), a spectral line
    "labels.txt": (
        "0.000000\t0.000000\tHello\n0.125000\t0.500000\tAI\n\\\t100.0\t3000.0\n"
        "0.500000\t0.750000\tMBP\n1.000000\t1.000000\tworld\n1.000000\t1.250000\tE\n"
    ),
    # Papagayo as Papagayo-NG saves it (0-based frames), a Unicode word
    "papagayo.pgo": (
        "lipsync version 1\nsound.wav\n24\n40\n1\n\tVoice 1\n\tÉcoute moi\n\t1\n"
        "\t\tÉcoute moi\n\t\t0\n\t\t30\n\t\t2\n\t\t\tÉcoute 0 12 3\n\t\t\t\t0 E\n"
        "\t\t\t\t5 etc\n\t\t\t\t9 U\n\t\t\tmoi 14 30 2\n\t\t\t\t14 MBP\n\t\t\t\t18 WQ\n"
    ),
}
FPS = 24


def _import(tmp_path, name, *extra):
    src = tmp_path / name
    src.write_text(SAMPLES[name], encoding="utf-8")
    track = tmp_path / f"{name}.track"
    assert main(["import", str(src), "--to", str(track), "--fps", str(FPS), *extra]) == 0
    return load_track(track)


def _events(tf, kt):
    return [(int(e.frame), e.key) for e in tf.keytrack(kt).events]


def test_rhubarb_tsv_sample(tmp_path):
    tf = _import(tmp_path, "rhubarb.tsv", "--keytrack", "mouth")
    # 0.05 s * 24 = 1.2 -> frame 1; 0.27 -> 6.48 -> 6; 0.31 -> 7.44 -> 7 ...
    assert _events(tf, "mouth") == [(0, "X"), (1, "D"), (6, "C"), (7, "B"), (10, "X"),
                                    (11, "B"), (16, "X")]  # fmt: skip


def test_headerless_and_moho_dat_are_the_same(tmp_path):
    a = _import(tmp_path, "headerless.dat", "--keytrack", "mouth")
    b = _import(tmp_path, "moho.dat", "--keytrack", "mouth")
    assert (
        _events(a, "mouth")
        == _events(b, "mouth")
        == [(0, "rest"), (3, "E"), (10, "MBP"), (11, "E"), (19, "rest")]
    )  # 1-based in the file, 0-based here


def test_audacity_point_labels_are_marks_and_regions_events(tmp_path):
    tf = _import(tmp_path, "labels.txt", "--keytrack", "mouth")
    assert [(int(m.frame), m.char) for m in tf.marks] == [(0, "H"), (24, "w")]
    assert _events(tf, "mouth") == [(3, "AI"), (12, "MBP"), (24, "E")]


def test_papagayo_voice_words_and_phonemes(tmp_path):
    tf = _import(tmp_path, "papagayo.pgo")
    assert _events(tf, "Voice_1") == [(0, "E"), (5, "etc"), (9, "U"), (14, "MBP"), (18, "WQ")]
    assert [(int(m.frame), m.char) for m in tf.marks] == [(0, "É"), (14, "m")]


@pytest.mark.parametrize(
    "name,fmt,keytrack",
    [("rhubarb.tsv", "tsv", "mouth"), ("rhubarb.json", "json", "mouth"),
     ("rhubarb.xml", "xml", "mouth"), ("moho.dat", "dat", "mouth"),
     ("labels.txt", "labels", "mouth"), ("papagayo.pgo", "pgo", "Voice_1")],
)  # fmt: skip
def test_import_export_import_keeps_what_the_format_holds(tmp_path, name, fmt, keytrack):
    extra = [] if fmt == "pgo" else ["--keytrack", keytrack]
    first = _import(tmp_path, name, *extra)
    out = tmp_path / f"again.{fmt if fmt != 'labels' else 'txt'}"
    assert main(["export", first.path, "--keytrack", keytrack, "-o", str(out)]) == 0
    track2 = tmp_path / "second.track"
    args = ["import", str(out), "--to", str(track2), "--fps", str(FPS)]
    assert main(args + extra) == 0
    second = load_track(track2)
    got, want = _events(second, keytrack), _events(first, keytrack)
    rest = "rest" if fmt == "dat" else "X"
    if fmt in ("tsv", "json", "xml", "dat") and want[-1][1] != rest:
        want = want + [(got[-1][0], rest)]  # the closing rest cue export adds
    assert got == want
    if fmt in ("labels", "pgo"):
        assert [(m.frame, m.char) for m in second.marks] == [(m.frame, m.char) for m in first.marks]


def test_unmapped_names_are_all_listed_and_nothing_is_written(frog):
    src = frog / "cues.tsv"
    src.write_text("0.00\tX\n0.50\tQ\n1.00\tD\n1.50\tZ\n", encoding="utf-8")
    before = (frog / "frog.track").read_bytes()
    args = ["import", str(src), "--to", str(frog / "frog.track"), "--keytrack", "head"]
    assert main(args + ["--map", "X=closed"]) == 1
    assert (frog / "frog.track").read_bytes() == before
    # and with --drop-unmapped the mapped ones go in
    assert main(args + ["--map", "X=closed,D=wide", "--drop-unmapped"]) == 0
    kt = load_track(frog / "frog.track").keytrack("head")
    assert [(int(e.frame), e.key) for e in kt.events_between(0, 36)] == [
        (0, "closed"),
        (24, "wide"),
    ]


def test_unmapped_error_message_lists_each_name(frog, capsys):
    src = frog / "cues.tsv"
    src.write_text("0.00\tX\n0.50\tQ\n1.00\tD\n1.50\tZ\n", encoding="utf-8")
    args = ["import", str(src), "--to", str(frog / "frog.track"), "--keytrack", "head"]
    assert main(args) == 1
    err = capsys.readouterr().err
    assert "4 name(s) map to no key" in err
    for name in "XQDZ":
        assert name in err


@pytest.mark.parametrize(
    "name,text,line",
    [("bad.tsv", "0.00\tX\n0.5 D\n", 2), ("bad.dat", "MohoSwitch1\n1 rest\nx E\n", 3),
     ("bad.txt", "0.0\t0.1\tA\nnope\n", 2), ("bad.json", '{"mouthCues": [\n  {"start": }]}', 2)],
)  # fmt: skip
def test_a_bad_peer_file_names_file_and_line_and_changes_nothing(frog, capsys, name, text, line):
    src = frog / name
    src.write_text(text, encoding="utf-8")
    before = (frog / "frog.track").read_bytes()
    args = ["import", str(src), "--to", str(frog / "frog.track"), "--keytrack", "head"]
    assert main(args) == 1
    assert f"{src}:{line}:" in capsys.readouterr().err
    assert (frog / "frog.track").read_bytes() == before


def test_import_replaces_only_the_imported_span_as_one_undoable_edit(frog):
    track = load_track(frog / "frog.track")
    before = [(e.frame, e.key) for e in track.keytrack("head").events]
    marks_before = [(m.frame, m.char) for m in track.marks]
    text = "0.50\tclosed\n0.75\twide\n1.00\topen\n"  # frames 12, 18, 24
    from soundsync_tui.interop.rhubarb import read_tsv

    edit, notes = import_edit(
        track, read_tsv(text), 24, {"mouth": "head"}, NameMap(), {"head": None}
    )
    history = History()
    history.do(edit)
    after = [(e.frame, e.key) for e in track.keytrack("head").events]
    assert [x for x in after if 12 <= x[0] <= 24] == [(12, "closed"), (18, "wide"), (24, "open")]
    assert [x for x in after if not 12 <= x[0] <= 24] == [x for x in before if not 12 <= x[0] <= 24]
    assert [(m.frame, m.char) for m in track.marks] == marks_before  # no words: marks kept
    history.undo()
    assert [(e.frame, e.key) for e in track.keytrack("head").events] == before
    assert notes == []


def test_built_in_maps():
    assert NameMap(["rhubarb:preston"])("A") == "MBP"
    assert NameMap(["preston:rhubarb"])("WQ") == "F"
    assert NameMap(["arpabet:preston"])("OW1") == "O"
    assert NameMap(["arpabet:rhubarb", "A=closed"])("M") == "closed"
    with pytest.raises(InteropError, match="built-in map"):
        NameMap(["no-such-map"])


def test_map_file(tmp_path):
    f = tmp_path / "names.map"
    f.write_text("# mouth names\nA closed\nB=open\n", encoding="utf-8")
    m = NameMap([str(f)])
    assert (m("A"), m("B"), m("C")) == ("closed", "open", "C")


def test_opentoonz_flavour_writes_lowercase_preston_blair(frog, capsys):
    out = frog / "o.dat"
    args = ["export", str(frog / "frog.track"), "--keytrack", "head", "-o", str(out)]
    assert main(args + ["--opentoonz"]) == 1  # the keyset's own names are not Preston Blair
    assert "open" in capsys.readouterr().err
    m = "open=E,closed=MBP,wide=AI,open2=O,croak=U"
    assert main(args + ["--opentoonz", "--map", m]) == 0
    lines = out.read_text().splitlines()
    assert lines[0] == "MohoSwitch1"
    assert {ln.split()[1] for ln in lines[1:]} <= {"ai", "e", "o", "u", "mbp", "rest"}


def test_weight_table_agrees_with_the_model_curves():
    rng = np.random.default_rng(7)
    for _ in range(100):
        frames = sorted(rng.choice(80, size=rng.integers(1, 9), replace=False))
        lines = ["fps 24", "begin keytrack k"]
        for f in frames:
            key, smooth = rng.choice(list("abc")), rng.choice(["flat", "linear", "smooth"])
            lines.append(f"\tevent {f} {key} {smooth} {rng.choice([1.0, 0.5, 0.3])}")
        events = parse_track("\n".join(lines + ["end", ""])).keytrack("k").events
        at = np.arange(-3, 90, 0.25)
        table = weights.weight_table(events, at, ["a", "b", "c"])
        want = np.array([[weights_at(events, f).get(k, 0.0) for k in "abc"] for f in at])
        np.testing.assert_allclose(table, want, atol=1e-9)


def test_curves_csv_and_json(frog):
    out = frog / "w.csv"
    assert main(["export", str(frog / "frog.track"), "--keytrack", "head", "-o", str(out)]) == 0
    rows = out.read_text().splitlines()
    head = rows[0].split(",")
    assert head[:2] == ["frame", "seconds"] and "closed" in head and "croak" in head
    track = load_track(frog / "frog.track")
    events = track.keytrack("head").events
    for row in rows[1:40:7]:
        cells = row.split(",")
        f = int(cells[0])
        w = weights_at(events, f)
        for name, cell in zip(head[2:], cells[2:], strict=True):
            assert abs(float(cell) - w.get(name, 0.0)) < 1e-6
    jout = frog / "w.json"
    assert (
        main(["export", str(frog / "frog.track"), "--format", "curves-json", "-o", str(jout)]) == 0
    )
    body = json.loads(jout.read_text())
    assert body["fps"] == 24 and set(body["keytracks"]) == {"head", "foot"}
    assert len(body["keytracks"]["head"]["closed"]) == body["frames"] == len(rows) - 1


def test_format_from_extension_and_unknown():
    assert formats.format_of("a.TextGrid", None, formats.IMPORT_FORMATS) == "textgrid"
    with pytest.raises(InteropError, match="--format"):
        formats.format_of("a.bin", None, formats.IMPORT_FORMATS)


def test_several_keytracks_write_one_file_each(frog):
    out = frog / "all.tsv"
    assert main(["export", str(frog / "frog.track"), "-o", str(out)]) == 0
    assert (frog / "all.head.tsv").exists() and (frog / "all.foot.tsv").exists()
