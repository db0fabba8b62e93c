"""Files that other tools wrote: openfacefx's Rhubarb TSV/XML/JSON, Moho .dat
and Papagayo .pgo, praatio's TextGrids -- imported into the same events as the
peer reads them, and what we export read back by the peer into the same cues."""

import pytest
from openfacefx import importers as peer
from praatio import textgrid as praat_tg
from praatio.data_classes.interval_tier import IntervalTier

from soundsync_tui.cli import main
from soundsync_tui.model.track import load_track

TEXT = "Ribbit, said the frog, and it jumped over the log."
FPS = 24


def _events(path, keytrack="mouth"):
    kt = load_track(path).keytrack(keytrack)
    return [(int(e.frame), e.key) for e in kt.events]


def _expected(intervals):
    """Events as the peer's intervals say: a cue start at frame round(t * fps),
    consecutive equal shapes one event."""
    out = []
    for start, _end, shape in intervals:
        frame = round(start * FPS)
        if out and out[-1][0] == frame:
            out[-1] = (frame, shape)
        elif not out or out[-1][1] != shape:
            out.append((frame, shape))
    return out


@pytest.fixture(scope="module")
def peer_files(tmp_path_factory, openfacefx):
    folder = tmp_path_factory.mktemp("peer")
    for fmt, name in [("tsv", "a.tsv"), ("xml", "a.xml"), ("json-cues", "a.json"),
                      ("dat", "a.dat"), ("pgo", "a.pgo")]:  # fmt: skip
        args = ["naive", "--text", TEXT, "--duration", "3", "--fps", str(FPS), "-o", name]
        args += ["--cue-format", fmt]
        if fmt == "dat":
            args.append("--no-dat-preston-blair")  # Rhubarb letters, as the others
        openfacefx(*args, cwd=folder)
    return folder


@pytest.mark.parametrize("name", ["a.tsv", "a.xml", "a.json", "a.dat"])
def test_peer_cue_files_import_as_the_peer_reads_them(peer_files, tmp_path, name):
    track = tmp_path / "t.track"
    args = ["import", str(peer_files / name), "--to", str(track), "--keytrack", "mouth"]
    assert main(args + ["--fps", str(FPS)]) == 0
    text = (peer_files / name).read_text()
    if name.endswith(".dat"):
        intervals, _ = peer.parse_moho_dat(text, FPS)
    else:
        parse = {"tsv": peer.parse_rhubarb_tsv, "xml": peer.parse_rhubarb_xml,
                 "json": peer.parse_rhubarb_json}[name.rsplit(".", 1)[1]]  # fmt: skip
        intervals, _ = parse(text)
    got = _events(track)
    assert len(got) > 10
    assert got == _expected(intervals)


def test_every_peer_format_gives_the_same_events(peer_files, tmp_path):
    results = {}
    for name in ["a.tsv", "a.xml", "a.json", "a.dat"]:
        track = tmp_path / f"{name}.track"
        args = ["import", str(peer_files / name), "--to", str(track), "--fps", str(FPS)]
        assert main(args + ["--keytrack", "mouth"]) == 0
        results[name] = _events(track)
    for name in ["a.xml", "a.json", "a.dat"]:
        assert results[name] == results["a.tsv"], name


def test_peer_pgo_imports_as_the_peer_reads_it(peer_files, tmp_path):
    """openfacefx writes .pgo frames 1-based (Papagayo itself writes 0-based):
    --pgo-base 1 reads them; the voice becomes a keytrack of its name (Voice_1)."""
    track = tmp_path / "p.track"
    args = ["import", str(peer_files / "a.pgo"), "--to", str(track), "--pgo-base", "1"]
    assert main(args) == 0
    intervals, _dur, fps = peer.parse_pgo((peer_files / "a.pgo").read_text())
    assert fps == FPS
    got = _events(track, "Voice_1")
    assert len(got) > 10
    assert got == _expected(intervals)


@pytest.mark.parametrize("fmt,parse", [
    ("tsv", peer.parse_rhubarb_tsv), ("xml", peer.parse_rhubarb_xml),
    ("json", peer.parse_rhubarb_json),
])  # fmt: skip
def test_the_peer_reads_our_rhubarb_export_back_into_our_cues(frog, fmt, parse):
    out = frog / f"head.{fmt}"
    m = "open=C,closed=A,wide=D,open2=E,croak=F"
    assert main(["export", str(frog / "frog.track"), "--keytrack", "head", "-o", str(out),
                 "--map", m]) == 0  # fmt: skip
    intervals, _ = parse(out.read_text())
    track = load_track(frog / "frog.track")
    names = dict(p.split("=") for p in m.split(","))
    events = []
    for e in track.keytrack("head").events:
        if not events or events[-1][1] != names[e.key]:
            events.append((int(e.frame), names[e.key]))
    got = [(round(s * FPS), shape) for s, _e, shape in intervals]
    assert got[: len(events)] == events
    last = load_track(frog / "frog.track").keytrack("head").events[-1].frame
    if fmt == "tsv":  # the closing row bounds the last cue (the peer reads it so)
        closing = out.read_text().splitlines()[-1].split("\t")
        assert closing[1] == "X" and float(closing[0]) == round(intervals[-1][1], 2)
        assert round(intervals[-1][1] * FPS) > last
    else:  # JSON and XML end with a rest cue after the last event
        assert got[-1][1] == "X" and got[-1][0] > last


def test_the_peer_reads_our_dat_export_back(frog):
    out = frog / "head.dat"
    m = "open=E,closed=MBP,wide=AI,open2=O,croak=U"
    assert main(["export", str(frog / "frog.track"), "--keytrack", "head", "-o", str(out),
                 "--map", m]) == 0  # fmt: skip
    intervals, _ = peer.parse_moho_dat(out.read_text(), FPS)
    names = dict(p.split("=") for p in m.split(","))
    events = []
    for e in load_track(frog / "frog.track").keytrack("head").events:
        if not events or events[-1][1] != names[e.key]:
            events.append((int(e.frame), names[e.key]))
    got = [(round(s * FPS), shape) for s, _e, shape in intervals]
    assert got[: len(events)] == events
    assert out.read_text().splitlines()[1] == f"{events[0][0] + 1} {events[0][1]}"  # 1-based


def test_praatio_textgrid_words_and_phones_import(tmp_path):
    tg = praat_tg.Textgrid()
    words = [(0.0, 0.5, "hello"), (0.5, 1.0, ""), (1.0, 1.6, "world")]
    phones = [(0.0, 0.1, "HH"), (0.1, 0.2, "AH0"), (0.2, 0.3, "L"), (0.3, 0.5, "OW1"),
              (1.0, 1.1, "W"), (1.1, 1.3, "ER1"), (1.3, 1.45, "L"), (1.45, 1.6, "D")]  # fmt: skip
    tg.addTier(IntervalTier("words", words, 0, 1.6))
    tg.addTier(IntervalTier("phones", phones, 0, 1.6))
    src = tmp_path / "mfa.TextGrid"
    tg.save(str(src), format="long_textgrid", includeBlankSpaces=True)
    track = tmp_path / "t.track"
    args = ["import", str(src), "--to", str(track), "--keytrack", "mouth", "--fps", "24"]
    assert main(args + ["--map", "arpabet:rhubarb"]) == 0
    tf = load_track(track)
    assert [(int(m.frame), m.char) for m in tf.marks] == [(0, "h"), (24, "w")]
    # HH takes no shape of its own (X), AH->C, L->H, OW->F, W->F, ER->E, L->H, D->B
    assert [(int(e.frame), e.key) for e in tf.keytrack("mouth").events] == [
        (0, "X"), (2, "C"), (5, "H"), (7, "F"), (26, "E"), (31, "H"), (35, "B")
    ]  # fmt: skip


def test_praatio_reads_our_textgrid_export(frog):
    out = frog / "frog.TextGrid"
    assert main(["export", str(frog / "frog.track"), "-o", str(out)]) == 0
    tg = praat_tg.openTextgrid(str(out), includeEmptyIntervals=False)
    assert set(tg.tierNames) == {"head", "foot", "marks"}
    track = load_track(frog / "frog.track")
    head = tg.getTier("head").entries
    starts = [round(e.start * FPS) for e in head]
    frames = []
    for e in track.keytrack("head").events:
        if not frames or frames[-1][1] != e.key:
            frames.append((int(e.frame), e.key))
    assert list(zip(starts, [e.label for e in head], strict=True)) == frames
    marks = tg.getTier("marks").entries
    assert [(round(p.time * FPS), p.label) for p in marks] == [
        (int(m.frame), m.char) for m in track.marks
    ]
