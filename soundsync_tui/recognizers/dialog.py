"""The dialog recognizer: the spoken text, force-aligned to the sound by PocketSphinx,
gives timed phones -> mouth shapes; words' first letters can go to the marktrack.

Words the dictionary lacks (names, invented words) are pronounced from their
spelling.  Tolerant of text that does not match the sound.  The sound is also decoded
freely (phone recognition), which gives each aligned word a goodness of fit:
the alignment's acoustic score per 10 ms less the free decoding's over the same
frames.  A word that fits much worse than free decoding (``mismatch``) is taken
as not said, and its frames follow the free decoding.  When no alignment can be
made at all, every frame follows the free decoding (as the phoneme recognizer
does).
"""

from __future__ import annotations

import re

import numpy as np

from soundsync_tui.model.timing import seconds_to_frame

from . import sphinx
from .base import MarkMatch, RecognizerError, Result
from .phoneme import PhonemeRecognizer
from .speech import shapes_from_phones
from .spelling import guess_phones
from .text import words_of

ALIGN_OPTIONS = {
    "bestpath": False,
    "beam": 1e-80,
    "wbeam": 1e-60,
    "pbeam": 1e-80,
    "fillprob": 1e-20,
    "silprob": 1e-20,
}


def dictionary_words(words: list[tuple[str, str]]) -> tuple[list[tuple[str, str]], list[str]]:
    """``(written, dictionary word)`` for each word that can be aligned: words the
    dictionary lacks get a pronunciation guessed from their spelling; words with no
    letters a-z are left out.  Also returns notes saying which."""
    known, guessed, dropped = [], [], []
    for written, spoken in words:
        if sphinx.has_word(spoken, **ALIGN_OPTIONS):
            known.append((written, spoken))
            continue
        key = re.sub(r"[^a-z']", "", spoken)
        if key and not sphinx.has_word(key, **ALIGN_OPTIONS):
            phones = guess_phones(key)
            if phones:
                sphinx.add_word(key, phones, **ALIGN_OPTIONS)
                guessed.append(written)
        if key and sphinx.has_word(key, **ALIGN_OPTIONS):
            known.append((written, key))
        else:
            dropped.append(written)
    notes = []
    if guessed:
        notes.append("words not in the dictionary, pronounced from their spelling: " + " ".join(guessed))
    if dropped:
        notes.append("words that cannot be pronounced, left out: " + " ".join(dropped))
    return known, notes


def _is_filler(word: str) -> bool:
    return word.startswith(("<", "[", "+")) or word == "</s>"


def _frame_scores(free: list[sphinx.PhoneSegment], n: int) -> np.ndarray:
    """The free decoding's acoustic score spread over PocketSphinx frames."""
    out = np.zeros(n)
    for seg in free:
        a = max(0, int(round((seg.start - sphinx.SHIFT) / sphinx.FRAME)))
        b = min(n, int(round((seg.end - sphinx.SHIFT) / sphinx.FRAME)))
        if b > a:
            out[a:b] = seg.score / (b - a)
    return out


def doubtful_words(spoken, reference: np.ndarray, limit: float, reach: int = 1) -> set[int]:
    """Indices of the words taken as not said: a word whose fit is more than 1.5 x
    ``limit`` per frame worse than free decoding, or more than ``limit`` worse while
    it and its ``reach`` neighbours each side (weighted by length) are more than
    0.75 x ``limit`` worse.  Neighbours count because a word that was not said
    disturbs the alignment around it, and short words alone score noisily."""
    if limit <= 0 or not spoken:
        return set()
    diffs, lengths = [], []
    for w in spoken:
        a = max(0, int(round((w.start - sphinx.SHIFT) / sphinx.FRAME)))
        b = max(a + 1, int(round((w.end - sphinx.SHIFT) / sphinx.FRAME)))
        diffs.append(w.score - float(reference[a:b].sum()))
        lengths.append(b - a)
    out = set()
    for i in range(len(spoken)):
        lo, hi = max(0, i - reach), min(len(spoken), i + reach + 1)
        own = diffs[i] / lengths[i]
        around = sum(diffs[lo:hi]) / sum(lengths[lo:hi])
        if own < -1.5 * limit or (own < -limit and around < -0.75 * limit):
            out.add(i)
    return out


def _clip(free, start: float, end: float) -> list[tuple[str, float, float]]:
    out = []
    for seg in free:
        a, b = max(seg.start, start), min(seg.end, end)
        if b > a:
            out.append((seg.phone, a, b))
    return out


class DialogRecognizer(PhonemeRecognizer):
    """Mouth shapes from the sound guided by its text (typed, or a transcript file)."""

    name = "dialog"

    def run(self, mono, rate, fps, settings, job, *, text=None) -> Result:
        if text is None or not text.strip():
            raise RecognizerError("the dialog recognizer needs the spoken text (--text FILE)")
        job.step(0.0)
        known, notes = dictionary_words(words_of(text))
        pcm = sphinx.prepare(mono, rate)
        job.step(0.05)
        free = sphinx.recognise_phones(
            pcm, lambda f: job.step(0.05 + 0.4 * f), lw=float(settings["language_weight"])
        )
        aligned = []
        if known:
            tick = lambda f: job.step(0.45 + 0.45 * f)  # noqa: E731
            aligned = sphinx.align_words(pcm, [s for _, s in known], tick, **ALIGN_OPTIONS)
        spoken = [w for w in aligned if not _is_filler(w.word)]
        job.step(0.9)
        if not known or len(spoken) != len(known):
            notes.append("the text could not be aligned to the sound; shapes follow the sound alone")
            phones = [(p.phone, p.start, p.end) for p in free]
            return Result(shapes_from_phones(phones, mono, rate, fps, settings), [], notes)

        limit = float(settings.get("mismatch", 0.0))
        reference = _frame_scores(free, len(pcm) // 2 // 160 + 1)
        doubtful = {id(spoken[i]) for i in doubtful_words(spoken, reference, limit)}
        phones = []
        for w in aligned:
            if id(w) in doubtful:
                phones += _clip(free, w.start, w.end)
            else:
                phones += [(p.phone, p.start, p.end) for p in w.phones]
        matches = shapes_from_phones(phones, mono, rate, fps, settings)
        marks = []
        pairs = list(zip(known, spoken, strict=True))
        if doubtful:
            notes.append(
                "words that do not seem to match the sound (shapes there follow the sound): "
                + " ".join(written for (written, _), seg in pairs if id(seg) in doubtful)
            )
        if settings.get("marks", "on") == "on":
            for (written, _), seg in pairs:
                char = next((c for c in written if c.isprintable() and not c.isspace()), None)
                if char and id(seg) not in doubtful:
                    marks.append(MarkMatch(max(0, seconds_to_frame(seg.start, fps)), char))
        return Result(matches, marks, notes)
