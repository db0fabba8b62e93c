"""The dialog recognizer: the spoken text, force-aligned to the sound by PocketSphinx,
gives timed phones -> mouth shapes; words' first letters can go to the marktrack.

Tolerant of text that does not match the sound: words the dictionary does not
know are left out, and where the alignment cannot be made the recognizer falls
back to phone recognition (as the phoneme recognizer does).
"""

from __future__ import annotations

from soundsync_tui.model.timing import seconds_to_frame

from . import sphinx
from .base import MarkMatch, RecognizerError, Result
from .phoneme import PhonemeRecognizer
from .speech import shapes_from_phones
from .text import words_of

ALIGN_OPTIONS = {
    "bestpath": False,
    "beam": 1e-80,
    "wbeam": 1e-60,
    "pbeam": 1e-80,
    "fillprob": 1e-20,
    "silprob": 1e-20,
}


class DialogRecognizer(PhonemeRecognizer):
    """Mouth shapes from the sound guided by its text (typed, or a transcript file)."""

    name = "dialog"

    def run(self, mono, rate, fps, settings, job, *, text=None) -> Result:
        if text is None or not text.strip():
            raise RecognizerError("the dialog recognizer needs the spoken text (--text FILE)")
        job.step(0.0)
        words = words_of(text)
        known = [(w, s) for w, s in words if sphinx.has_word(s)]
        notes = []
        unknown = [w for w, s in words if not sphinx.has_word(s)]
        if unknown:
            notes.append("words not in the dictionary, left out: " + " ".join(unknown))
        pcm = sphinx.prepare(mono, rate)
        job.step(0.1)
        aligned = sphinx.align_words(pcm, [s for _, s in known], **ALIGN_OPTIONS) if known else []
        spoken = [w for w in aligned if not w.word.startswith(("<", "[", "+")) and w.word != "</s>"]
        job.step(0.8)
        if len(spoken) != len(known):
            result = super().run(mono, rate, fps, settings, job, text=None)
            notes.append("the text could not be aligned to the sound; shapes come from the sound alone")
            result.notes[:0] = notes
            return result
        phones = [(p.phone, p.start, p.end) for w in aligned for p in w.phones]
        matches = shapes_from_phones(phones, mono, rate, fps, settings)
        marks = []
        if settings.get("marks", "on") == "on":
            for (written, _), seg in zip(known, spoken, strict=True):
                char = next((c for c in written if c.isprintable() and not c.isspace()), None)
                if char:
                    marks.append(MarkMatch(max(0, seconds_to_frame(seg.start, fps)), char))
        return Result(matches, marks, notes)
