"""Regenerate the demo track's marks and mouth keytrack from the demo's sound.

The demo sound ``frog/sound/frog.wav`` is espeak-ng speaking :data:`TEXT` (the
command is in ``frog/sound/README.txt``), whose transcript ``frog/sound/frog.txt``
lies beside it, as in a user's project (the dialog recognizer finds
``SOUND-STEM.txt`` on its own).  This runs the project's ``dialog``
recognizer over it, as an animator would in the editor: one run per phrase
(the text cut at its punctuation, the sound cut at its pauses, each run over
the frames from one phrase's first sound to the next one's), with the head
keyset's keys linked to the recognizer's mouth shapes (:data:`LINKS`).  Each
run replaces the ``head`` keytrack's events and the marks of its frames
(each word's first letter at the word's start); everything else in
``frog.track`` (the ``foot`` keytrack, the order of the blocks) is kept as it
is, through the lossless model.  The file is then written in the layout
``soundsync-tui fmt`` gives (:func:`make`), so the demo is laid out as a
user's formatted project is.

No mark is moved by hand (:data:`MARK_FIXES` is empty): since the dialog
recognizer's alignment allows pauses between words, the words after the pause
in "frog, and I sing" land where espeak-ng says they start (before, "and" and
"I" were pulled about 5 frames early into the pause and the second "I" was
moved by hand).  tests/demo/test_demo_track.py checks every mark against
espeak-ng's own word timings.

Run from the checkout::

    python -m soundsync_tui.demo.make_frog          # rewrite frog/frog.track
    python -m soundsync_tui.demo.make_frog --check  # only say whether it is current
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

import numpy as np

from soundsync_tui.audio.source import open_sound
from soundsync_tui.model import Link, load_keyset, load_track, parse_track
from soundsync_tui.model.edits import MoveMarks
from soundsync_tui.model.fmt import format_text
from soundsync_tui.model.range_edits import SetRecognizerConfig
from soundsync_tui.model.save import atomic_write
from soundsync_tui.recognizers.request import Request
from soundsync_tui.recognizers.speech import loudness_db

FROG = Path(__file__).resolve().parent / "frog"
TRACK = FROG / "frog.track"
KEYSET = FROG / "frog.keyset"
SOUND = FROG / "sound" / "frog.wav"

TRANSCRIPT = SOUND.with_suffix(".txt")
# what the sound says: its transcript, the one home of the text
TEXT = TRANSCRIPT.read_text(encoding="utf-8").strip()

# Rhubarb's mouth shapes (the dialog recognizer's default targets) on the frog's
# five head keys: closed lips for M/B/P, F/V and rest; the small open mouth for
# most consonants, short vowels and L; the wide mouth (teeth showing) for AA/AY;
# the tall round mouth for rounded and puckered vowels.  croak is not speech.
LINKS = {
    "A": "closed",
    "B": "open",
    "C": "open",
    "D": "wide",
    "E": "open2",
    "F": "open2",
    "G": "closed",
    "H": "open",
    "X": "closed",
}

# Word index in TEXT (from 0) -> the frame its mark is moved to by hand (none needed).
MARK_FIXES: dict[int, int] = {}

LINKED_RECOGNIZERS = ("dialog", "phoneme")  # their mouth-shape targets share LINKS

SILENCE_DB = -38.0  # as the dialog recognizer's default silence_db
PAUSE_FRAMES = 3  # quiet frames that make a pause between phrases


def phrases(text: str = TEXT) -> list[str]:
    """The text cut after each . , ; : ! or ?"""
    return [p.strip() for p in re.findall(r"[^.,;:!?]+[.,;:!?]*", text) if p.strip()]


def phrase_starts(mono: np.ndarray, rate: int, fps: float) -> list[int]:
    """The first loud frame after each pause inside the sound (not before the
    first sound or after the last)."""
    quiet = loudness_db(mono, rate, fps) < SILENCE_DB
    loud = np.flatnonzero(~quiet)
    if len(loud) == 0:
        return []
    starts, run = [], 0
    for f in range(int(loud[0]), int(loud[-1]) + 1):
        if quiet[f]:
            run += 1
            continue
        if run >= PAUSE_FRAMES:
            starts.append(f)
        run = 0
    return starts


def regenerate(track_path: Path = TRACK, keyset_path: Path = KEYSET, sound_path: Path = SOUND):
    """The demo track with its head keytrack and marks made anew (not saved)."""
    track = load_track(track_path)
    keyset = load_keyset(keyset_path)
    with open_sound(str(sound_path)) as src:
        samples, rate = src.read(), src.rate
    mono = samples if samples.ndim == 1 else samples.mean(axis=1)
    n = int(round(len(mono) / rate * track.fps))
    texts = phrases()
    starts = phrase_starts(mono, rate, track.fps)
    if len(starts) != len(texts) - 1:
        raise SystemExit(
            f"the sound has {len(starts) + 1} phrases (pauses before frames {starts}), "
            f"the text {len(texts)}: {texts}"
        )
    edges = [0, *starts, n]
    links = [Link(target, "head", key) for target, key in LINKS.items()]
    for text, start, stop in zip(texts, edges[:-1], edges[1:], strict=True):
        request = Request("dialog", {}, links, sound_path, (start, stop - 1), track.fps, text)
        request.plan(keyset)
        result = request.run()
        request.edit(result, track, keyset).apply()
        for note in result.notes:
            print(f"frames {start}..{stop - 1}: note: {note}", file=sys.stderr)
    marks = list(track.marks)
    words = TEXT.split()
    if len(marks) != len(words):
        raise SystemExit(f"{len(marks)} marks for {len(words)} words: {marks}")
    for index, frame in MARK_FIXES.items():
        mark = marks[index]
        print(f"mark {mark.char!r} of {words[index]!r}: frame {mark.frame:g} -> {frame}")
        MoveMarks(track, [mark], frame - mark.frame).apply()
    # the links kept in the track, so the editor's recognizer screen (R) can run
    # dialog or phoneme on the demo at once
    for name in LINKED_RECOGNIZERS:
        SetRecognizerConfig(track, name, {}, links).apply()
    return track


def make(track_path: Path = TRACK, keyset_path: Path = KEYSET, sound_path: Path = SOUND) -> bytes:
    """The regenerated track file's bytes, in the canonical layout of
    :func:`~soundsync_tui.model.fmt.format_text` (what ``fmt`` writes)."""
    track = regenerate(track_path, keyset_path, sound_path)
    data = format_text(track.doc).encode("utf-8")
    parse_track(data, str(track_path))  # still a track file
    return data


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--check",
        action="store_true",
        help="do not write; exit 1 when frog.track is not what this makes",
    )
    args = parser.parse_args(argv)
    new = make()
    if args.check:
        same = new == TRACK.read_bytes()
        print("frog.track is current" if same else "frog.track differs from what this makes")
        return 0 if same else 1
    atomic_write(TRACK, new)
    print(f"wrote {TRACK}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
