"""The dialog recognizer: the spoken text, force-aligned to the sound by PocketSphinx,
gives timed phones -> mouth shapes; words' first letters can go to the marktrack.

Words the dictionary lacks (names, invented words) are pronounced from their
spelling.  Tolerant of text that does not match the sound.  The sound is also decoded
freely (phone recognition), which gives each aligned word a goodness of fit:
the alignment's acoustic score per 10 ms less the free decoding's over the same
frames.  A word that fits much worse than free decoding (``mismatch``) is taken
as not said, and its frames follow the free decoding.  When no alignment can be
made at all, every frame follows the free decoding (as the phoneme recognizer
does).  The free decoding is made only for the pieces of the sound where a word
might be doubted (:func:`fits`, ``NARROW_BEAMS``): when the text aligns well,
the alignment alone makes the shapes.
"""

from __future__ import annotations

import re

import numpy as np

from soundsync_tui.model.text import mark_problem
from soundsync_tui.model.timing import seconds_to_frame

from . import forced_alignment, sphinx
from .base import MarkMatch, Result, TextNeeded
from .phoneme import PhonemeRecognizer
from .pieces import cut_points
from .speech import loudness_db, shapes_from_phones
from .spelling import guess_phones
from .text import words_of

# The words' fit is first measured against a free decoding with narrower beams
# (PocketSphinx's beam and pbeam; its defaults are 1e-48), which costs less than
# half as much and made each word's fit at most 9.3 units per 10 ms better than the
# full search did (310 words of the batch lines); only when a word might be
# doubted with ``SURE`` to spare that
# way is the full search run and the words judged on it, as before
# (bench/RESULTS.md).  The phones shown where the text is not followed come from
# the full search.
NARROW_BEAMS: tuple[tuple[str, float], ...] = (("beam", 1e-4), ("pbeam", 1e-4))
FULL_BEAMS: tuple[tuple[str, float], ...] = ()
SURE = 10.0  # per 10 ms, PocketSphinx log units (base 1.0001), as ``mismatch``
SURELY = 40.0  # a word aligned 1.5 x mismatch + this worse than 0 per 10 ms is doubted
NARROW_WORDS = 12  # a piece of more words has some word doubted too often to try narrow

ALIGN_OPTIONS = {
    "bestpath": False,
    "beam": 1e-80,
    "wbeam": 1e-60,
    "pbeam": 1e-80,
    "fillprob": 1e-20,
    "silprob": 0.005,  # PocketSphinx's default: a pause may come between words
}


_GUESSED: set[str] = set()  # words this process added to the dictionary


def dictionary_words(words: list[tuple[str, str]]) -> tuple[list[tuple[str, str]], list[str]]:
    """``(written, dictionary word)`` for each word that can be aligned: words the
    dictionary lacks get a pronunciation guessed from their spelling; words with no
    letters a-z are left out.  Also returns notes saying which."""
    known, guessed, dropped = [], [], []
    for written, spoken in words:
        if spoken not in _GUESSED and sphinx.has_word(spoken, **ALIGN_OPTIONS):
            known.append((written, spoken))
            continue
        key = re.sub(r"[^a-z']", "", spoken)
        if key in _GUESSED:
            guessed.append(written)
        elif key and not sphinx.has_word(key, **ALIGN_OPTIONS):
            phones = guess_phones(key)
            if phones:
                sphinx.add_word(key, phones, **ALIGN_OPTIONS)
                _GUESSED.add(key)
                guessed.append(written)
        if key and sphinx.has_word(key, **ALIGN_OPTIONS):
            known.append((written, key))
        else:
            dropped.append(written)
    notes = []
    if guessed:
        notes.append(
            "words not in the dictionary, pronounced from their spelling: " + " ".join(guessed)
        )
    if dropped:
        notes.append("words that cannot be pronounced, left out: " + " ".join(dropped))
    return known, notes


def _is_filler(word: str) -> bool:
    return word.startswith(("<", "[", "+")) or word == "</s>"


def _frame_scores(free: list[sphinx.PhoneSegment], n: int) -> np.ndarray:
    """The free decoding's acoustic score spread over 10 ms frames (times from the
    sound's start, as the aligned words')."""
    out = np.zeros(n)
    for seg in free:
        a = max(0, int(round((seg.start - sphinx.SHIFT) / sphinx.FRAME)))
        b = min(n, int(round((seg.end - sphinx.SHIFT) / sphinx.FRAME)))
        if b > a:
            out[a:b] = seg.score / (b - a)
    return out


def doubtful_words(
    spoken, reference: np.ndarray, limit: float, reach: int = 1, sure: float = 0.0
) -> set[int]:
    """Indices of the words taken as not said: a word whose fit is more than 1.5 x
    ``limit`` per frame worse than free decoding, or more than ``limit`` worse while
    it and its ``reach`` neighbours each side (weighted by length) are more than
    0.75 x ``limit`` worse.  Neighbours count because a word that was not said
    disturbs the alignment around it, and short words alone score noisily.

    ``sure``: each bound raised by that much, so that no word is left out that
    might be doubted against a reference up to ``sure`` per frame lower."""
    if limit <= 0 or not spoken:
        return set()
    diffs, lengths = [], []
    for w in spoken:
        a, b = _frames(w)
        diffs.append(w.score - float(reference[a:b].sum()))
        lengths.append(b - a)
    out = set()
    for i in range(len(spoken)):
        lo, hi = max(0, i - reach), min(len(spoken), i + reach + 1)
        own = diffs[i] / lengths[i] - sure
        around = sum(diffs[lo:hi]) / sum(lengths[lo:hi]) - sure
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


def _within(word: sphinx.WordSegment, lo: float, hi: float) -> sphinx.WordSegment:
    """``word`` with its start and end kept inside ``lo..hi`` (the alignment may put
    a word's edge in the quiet padding around a piece)."""
    start, end = min(max(word.start, lo), hi), max(min(word.end, hi), lo)
    if (start, end) == (word.start, word.end):
        return word
    return sphinx.WordSegment(word.word, start, end, word.phones, word.score)


def _onset(
    word: sphinx.WordSegment, db: np.ndarray, quiet: float, fps: float, leading: bool = False
) -> int:
    """The frame a word is first heard: its aligned start, moved past a pause the
    alignment gave it (alignment prefers words to pauses): past the first quiet run
    in the word's first half, else to its first loud frame.  For the ``leading``
    word of a piece only the quiet before it is skipped: sound before a pause in
    it cannot be the end of an earlier word."""
    first = max(0, seconds_to_frame(word.start, fps))
    last = max(first, min(len(db), seconds_to_frame(word.end, fps)))
    half = first + (last - first + 1) // 2
    f = first
    while f < half and db[f] >= quiet:
        f += 1
    if f < half and f > first and not leading:  # a pause: the word starts after it
        while f < last and db[f] < quiet:
            f += 1
        return f if f < last else first
    f = first
    while f < last and db[f] < quiet:
        f += 1
    return f if f < last else first


class _FreeDecoding:
    """Phone recognition over the sound, piece by piece (cut at pauses, as the phoneme
    recognizer's ``best_path`` decoding), each piece decoded only when first asked
    for: when the text aligns well nothing needs it (:func:`fits`).

    ``segments(lo, hi)`` are the phones shapes follow where the text does not (the
    full search); ``reference(beams, words)`` the acoustic score per 10 ms the
    words' fit is measured against.  Both hold what decoding the whole sound
    would over those times (each piece is its own utterance).  Progress from
    ``start`` to ``start + span``: the narrow search's in the first third."""

    REACH = sphinx.PAD + 0.05  # a piece's phones reach into the quiet added around it

    def __init__(self, mono, rate, settings, job, start: float, span: float):
        self.mono, self.rate, self.settings, self.job = mono, rate, settings, job
        self.start, self.span = start, span
        self.pieces = cut_points(mono, rate, silence_db=float(settings["silence_db"]))
        self._made: dict[tuple, list[sphinx.PhoneSegment]] = {}
        self._pcm: dict[tuple[int, int], bytes] = {}

    def pcm(self, a: int, b: int) -> bytes:
        """``sphinx.prepare`` of samples ``a:b``, made once (the alignment and the
        free decodings of a piece decode the same sound)."""
        if (a, b) not in self._pcm:
            self._pcm[a, b] = sphinx.prepare(self.mono[a:b], self.rate)
        return self._pcm[a, b]

    def _decode(self, beams, lo: float, hi: float) -> list[sphinx.PhoneSegment]:
        """The phones of every piece that may reach into ``lo..hi`` seconds."""
        third = self.span / 3
        start, span = (
            (self.start, third) if beams == NARROW_BEAMS else (self.start + third, 2 * third)
        )
        total = max(1, len(self.mono))
        out = []
        for a, b in self.pieces:
            if b / self.rate + self.REACH < lo or a / self.rate - self.REACH > hi:
                continue
            if (beams, a) not in self._made:

                def tick(f, a=a, b=b):
                    self.job.step(start + span * (a + f * (b - a)) / total)

                options = {"lw": float(self.settings["language_weight"]), **dict(beams)}
                at = a / self.rate
                phones = sphinx.recognise_phones(
                    self.pcm(a, b), tick, beside=ALIGN_OPTIONS, **options
                )
                self._made[beams, a] = [
                    sphinx.PhoneSegment(seg.phone, seg.start + at, seg.end + at, seg.score)
                    for seg in phones
                ]
            out += self._made[beams, a]
        return out

    def segments(self, lo: float = 0.0, hi: float = float("inf")) -> list[sphinx.PhoneSegment]:
        return self._decode(FULL_BEAMS, lo, hi)

    def reference(self, beams, words) -> np.ndarray:
        n = int(len(self.mono) / self.rate / sphinx.FRAME) + 200
        lo, hi = min(w.start for w in words), max(w.end for w in words)
        return _frame_scores(self._decode(beams, lo, hi), n)


def _frames(word: sphinx.WordSegment) -> tuple[int, int]:
    """The 10 ms frames a word covers (at least one)."""
    a = max(0, int(round((word.start - sphinx.SHIFT) / sphinx.FRAME)))
    return a, max(a + 1, int(round((word.end - sphinx.SHIFT) / sphinx.FRAME)))


def fits(spoken, limit: float) -> bool:
    """Whether every word of ``spoken`` scores at least ``-limit`` per 10 ms aligned,
    so that none can be doubted whatever the free decoding: a word's fit is its
    score less the free decoding's over its frames, and the free decoding's best
    path scores below 0 over a word (senone scores are normalised to the frame's
    best, transitions cost; at most -1.1 per 10 ms on each of about 1600 words
    of the benchmark's corpora, bench/RESULTS.md)."""
    for w in spoken:
        a, b = _frames(w)
        if w.score < -limit * (b - a):
            return False
    return True


class DialogRecognizer(PhonemeRecognizer):
    """Mouth shapes from the sound guided by its text (typed, or a transcript file)."""

    name = "dialog"

    def run(self, mono, rate, fps, settings, job, *, text=None) -> Result:
        if text is None or not text.strip():
            raise TextNeeded("the dialog recognizer needs the spoken text (--text FILE)")
        job.step(0.0)
        known, notes = dictionary_words(words_of(text))
        free = _FreeDecoding(mono, rate, settings, job, 0.6, 0.38)
        groups = self._groups(mono, rate, settings, known, job) if known else None
        if not groups:
            notes.append(
                "the text could not be aligned to the sound; shapes follow the sound alone"
            )
            phones = [(p.phone, p.start, p.end) for p in free.segments()]
            return Result(
                shapes_from_phones(phones, mono, rate, fps, settings, job.reference), [], notes
            )
        limit = float(settings.get("mismatch", 0.0))
        total = max(1, len(mono))
        aligned_groups = []
        for a, b, words in groups:
            lo, hi = a / rate, b / rate
            aligned = []
            if words:
                tick = lambda f, a=a, b=b: job.step(0.1 + 0.5 * (a + f * (b - a)) / total)  # noqa: E731
                pcm = free.pcm(a, b)
                aligned = forced_alignment.align_words(
                    pcm, [s for _, s in words], tick, **ALIGN_OPTIONS
                )
                aligned = [sphinx.shifted(w, lo) for w in aligned]
            aligned_groups.append((lo, hi, words, aligned))
        phones, pairs, doubtful, lost = [], [], set(), []
        for lo, hi, words, aligned in aligned_groups:
            spoken = [w for w in aligned if not _is_filler(w.word)]
            if len(spoken) != len(words):
                phones += _clip(free.segments(lo, hi), lo, hi)
                lost += [written for written, _ in words]
                continue
            # the free decoding only where a word might be doubted (see NARROW_BEAMS);
            # straight to the full search where one surely will be (it is needed then)
            if limit > 0 and not fits(spoken, limit):
                if (
                    len(spoken) > NARROW_WORDS
                    or not fits(spoken, 1.5 * limit + SURELY)
                    or doubtful_words(
                        spoken, free.reference(NARROW_BEAMS, spoken), limit, sure=SURE
                    )
                ):
                    found = doubtful_words(spoken, free.reference(FULL_BEAMS, spoken), limit)
                    doubtful |= {id(spoken[i]) for i in found}
            for w in aligned:
                if id(w) in doubtful:
                    phones += _clip(free.segments(w.start, w.end), w.start, w.end)
                else:
                    phones += [(p.phone, p.start, p.end) for p in w.phones]
            pairs += [(word, seg, lo, hi) for word, seg in zip(words, spoken, strict=True)]
        matches = shapes_from_phones(phones, mono, rate, fps, settings, job.reference)
        if lost:
            notes.append(
                "parts of the text could not be aligned; shapes there follow the sound: "
                + " ".join(lost)
            )
        if doubtful:
            notes.append(
                "words that do not seem to match the sound (shapes there follow the sound): "
                + " ".join(written for (written, _), seg, _, _ in pairs if id(seg) in doubtful)
            )
        marks = []
        if settings.get("marks", "on") == "on":
            db = loudness_db(mono, rate, fps, job.reference)
            quiet = float(settings["silence_db"])
            piece = None
            for (written, _), seg, lo, hi in pairs:
                leading, piece = piece != lo, lo
                char = next((c for c in written if mark_problem(c) is None), None)
                if char and id(seg) not in doubtful:
                    at = _onset(_within(seg, lo, hi), db, quiet, fps, leading)
                    marks.append(MarkMatch(at, char))
        return Result(matches, marks, notes)

    @staticmethod
    def _groups(mono, rate, settings, known, job):
        """``(start, end, words)``: the sound cut at pauses into pieces, each with the
        words the word-level alignment of the whole text puts there (one piece, all
        the words, for a short line); None when the text cannot be aligned."""
        pieces = cut_points(mono, rate, silence_db=float(settings["silence_db"]))
        if len(pieces) == 1:
            return [(0, len(mono), known)]
        pcm = sphinx.prepare(mono, rate)
        tick = lambda f: job.step(0.02 + 0.08 * f)  # noqa: E731
        times = sphinx.word_times(pcm, [s for _, s in known], tick, **ALIGN_OPTIONS)
        spoken = [t for t in times if not _is_filler(t[0])]
        if len(spoken) != len(known):
            return None
        groups = [(a, b, []) for a, b in pieces]
        j = 0
        for word, (_, start, end) in zip(known, spoken, strict=True):
            middle = (start + end) / 2 * rate
            while j + 1 < len(groups) and middle >= groups[j][1]:
                j += 1
            groups[j][2].append(word)
        return groups
