"""The demo track follows its sound: each word's mark is where espeak-ng (which
spoke the demo line) says the word starts, and the files check clean."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import soundfile as sf

from soundsync_dev.evaluation.espeak import PhonemeSegment, Utterance
from soundsync_tui.demo import make_frog
from soundsync_tui.model import load_keyset, load_track, save

DEMO = Path(__file__).resolve().parents[2] / "soundsync_tui" / "demo" / "frog"
README = DEMO / "sound" / "README.txt"
TOLERANCE = 2  # frames


SYNTH = """
import json, sys
import numpy as np
from soundsync_dev.evaluation.espeak import synthesize
u = synthesize(sys.argv[2], voice="en", rate_wpm=150, pitch=30)
np.save(sys.argv[1] + ".npy", u.samples)
with open(sys.argv[1] + ".json", "w") as f:
    json.dump({"rate": u.rate, "words": u.words,
               "phonemes": [(p.name, p.start, p.end) for p in u.phonemes]}, f)
"""


@pytest.fixture(scope="module")
def espeak_line(tmp_path_factory):
    """The demo line synthesised again with the README's voice, rate and pitch, in a
    fresh process: libespeak-ng's timings drift a little from one call to the next
    in one process, and only the first call reproduces the command line's sound."""
    readme = README.read_text()
    assert f'-v en -s 150 -p 30 -w frog.wav "{make_frog.TEXT}"' in readme
    out = tmp_path_factory.mktemp("espeak") / "line"
    subprocess.run([sys.executable, "-c", SYNTH, str(out), make_frog.TEXT], check=True, timeout=60)
    info = json.loads(out.with_suffix(".json").read_text())
    samples = np.load(out.with_suffix(".npy"))
    phonemes = [PhonemeSegment(*p) for p in info["phonemes"]]
    words = [tuple(w) for w in info["words"]]
    return Utterance(make_frog.TEXT, samples, info["rate"], phonemes, words)


def test_the_demo_sound_is_espeak_ngs_line_again(espeak_line):
    """The ground truth below holds for this very sound: its speech is the
    re-synthesised samples exactly (espeak-ng's command line adds silence at the end)."""
    u = espeak_line
    pcm, rate = sf.read(DEMO / "sound" / "frog.wav", dtype="int16")
    again = np.round(u.samples * 32768).astype(np.int16)
    assert rate == u.rate and len(pcm) >= len(again) > 0.8 * len(pcm)
    assert np.array_equal(pcm[: len(again)], again)
    assert not pcm[len(again) :].any()


def espeak_word_starts(u) -> list[tuple[str, list[float]]]:
    """For each word of the text, the frames (24 fps) where espeak-ng may say it starts:
    its word event; for a word espeak-ng runs into the one before ("I am" is one
    word event, aI a# m), any phoneme start after the earlier word event's and
    before the next's."""
    words = make_frog.TEXT.split()
    events = list(u.words)
    out, j = [], 0
    for word in words:
        if j < len(events) and word.strip(".,").startswith(events[j][0].strip(".,")):
            out.append((word, [events[j][1] * 24]))
            j += 1
            continue
        lo = events[j - 1][1] if j else 0.0
        hi = events[j][1] if j < len(events) else u.duration
        starts = [p.start * 24 for p in u.phonemes if lo < p.start < hi]
        assert starts, f"no phoneme for {word!r}"
        out.append((word, starts))
    assert j == len(events)
    return out


def check_marks(track_path: Path, u) -> None:
    track = load_track(track_path)
    marks = [(m.frame, m.char) for m in track.marks]
    expected = espeak_word_starts(u)
    assert [c for _, c in marks] == [w[0] for w, _ in expected]
    for (frame, _), (word, starts) in zip(marks, expected, strict=True):
        nearest = min(starts, key=lambda s: abs(s - frame))
        assert abs(frame - nearest) <= TOLERANCE, (word, frame, starts)


def test_demo_marks_are_within_two_frames_of_espeak_word_starts(espeak_line):
    check_marks(DEMO / "frog.track", espeak_line)


def test_demo_mouth_follows_the_pauses_and_keeps_the_foot():
    track = load_track(DEMO / "frog.track")
    assert not [d for d in track.diagnostics if d.severity == "error"]
    head = track.keytrack("head")
    keys = {k.name for k in load_keyset(DEMO / "frog.keyset").sets["head"].keys}
    assert {e.key for e in head.events} <= keys - {"croak"}
    pcm, rate = sf.read(DEMO / "sound" / "frog.wav", dtype="float32")
    n = int(round(len(pcm) / rate * 24))
    assert head.events[0].frame == 0 and head.events[-1].frame < n

    def pose(frame):  # the key of the last event at or before the frame
        return [e.key for e in head.events if e.frame <= frame][-1]

    # the pauses after "Ribbit." (frames 12-19) and "frog," (41-43) and at the end
    assert pose(15) == pose(42) == pose(88) == "closed"
    assert pose(21) == "wide"  # "I"
    assert {pose(f) for f in range(20, 83)} >= {"open", "wide", "open2", "closed"}
    foot = track.keytrack("foot")
    assert [(e.frame, e.key, e.smooth, e.value) for e in foot.events] == [
        (0, "lift", "flat", 1.0),
        (12, "stomp", "linear", 1.0),
        (24, "lift", "smooth", 0.5),
    ]


def test_check_reports_no_errors_on_the_demo_files():
    for extra in ([], ["-nogeom"]):
        r = subprocess.run(
            [
                sys.executable,
                "-m",
                "soundsync_tui",
                "check",
                str(DEMO / "frog.track"),
                str(DEMO / "frog.keyset"),
                *extra,
            ],
            capture_output=True,
            text=True,
            timeout=60,
        )
        assert r.returncode == 0, r.stdout + r.stderr
        assert "error" not in (r.stdout + r.stderr).lower()
    # both files were read, as what they are, and hold no problem at all
    r = subprocess.run(
        [sys.executable, "-m", "soundsync_tui", "check", "--json"]
        + [str(DEMO / "frog.track"), str(DEMO / "frog.keyset")],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    report = json.loads(r.stdout)
    assert [(f["path"], f["kind"], f["diagnostics"]) for f in report["files"]] == [
        (str(DEMO / "frog.track"), "track", []),
        (str(DEMO / "frog.keyset"), "keyset", []),
    ]
    assert (report["errors"], report["warnings"]) == (0, 0)


def test_the_generator_makes_the_same_marks_from_the_sound(tmp_path, espeak_line):
    """make_frog run on a copy (the dialog recognizer, one run per phrase) keeps the
    file's other blocks and gives marks that pass the same check."""
    root = tmp_path / "frog"
    shutil.copytree(DEMO, root)
    before = (root / "frog.track").read_text()
    # an old, wrong marktrack and head keytrack are replaced
    old = before.replace("mark 49 I", "mark 14 I")
    (root / "frog.track").write_text(old)
    track = make_frog.regenerate(
        root / "frog.track", root / "frog.keyset", root / "sound" / "frog.wav"
    )
    save(track)
    after = (root / "frog.track").read_text()
    check_marks(root / "frog.track", espeak_line)
    assert after.split("begin keytrack foot")[1] == before.split("begin keytrack foot")[1]
    assert after.index("begin marktrack") < after.index("begin keytrack head")


def test_phoneme_closes_the_lips_on_the_bb_of_ribbit(espeak_line, demo_phoneme):
    """The phoneme recognizer, run over the demo's whole sound, shows the closed
    mouth within a frame of the "bb" of "Ribbit" (and of the "m" of "am")."""
    from soundsync_dev.evaluation.espeak import espeak_to_arpabet
    from soundsync_dev.evaluation.scoring import bilabial_closures

    matches = demo_phoneme.matches  # recognize() is analyse().matches
    bilabials = [p for p in espeak_line.phonemes if espeak_to_arpabet(p.name) in ("P", "B", "M")]
    assert [p.name for p in bilabials] == ["b", "m"] and bilabials[0].start < 0.3
    assert bilabial_closures(espeak_line, matches, 24) == (2, 2)
