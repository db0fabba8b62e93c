"""The phoneme recognizer: PocketSphinx allphone decoding -> phones -> mouth shapes."""

from __future__ import annotations

from . import sphinx
from .base import Recognizer, Result
from .pieces import cut_points
from .speech import shapes_from_phones


def free_phones(mono, rate, settings, job, start: float, span: float):
    """Phone recognition over the whole sound, piece by piece (cut at pauses), as
    ``PhoneSegment`` in seconds from the sound's start; progress from ``start`` to
    ``start + span``."""
    pieces = cut_points(mono, rate, silence_db=float(settings["silence_db"]))
    total = max(1, len(mono))
    out = []
    for a, b in pieces:
        pcm = sphinx.prepare(mono[a:b], rate)
        done = a / total

        def tick(f, done=done, a=a, b=b):
            job.step(start + span * (done + f * (b - a) / total))

        offset = a / rate
        for seg in sphinx.recognise_phones(pcm, tick, lw=float(settings["language_weight"])):
            out.append(sphinx.PhoneSegment(seg.phone, seg.start + offset, seg.end + offset, seg.score))
    return out


class PhonemeRecognizer(Recognizer):
    """Phones recognised from the sound alone (no text) become mouth shapes."""

    name = "phoneme"

    def run(self, mono, rate, fps, settings, job, *, text=None) -> Result:
        job.step(0.0)
        segs = free_phones(mono, rate, settings, job, 0.05, 0.85)
        phones = [(s.phone, s.start, s.end) for s in segs]
        return Result(shapes_from_phones(phones, mono, rate, fps, settings))
