"""The phoneme recognizer: PocketSphinx allphone decoding -> phones -> mouth shapes."""

from __future__ import annotations

from . import sphinx
from .base import Recognizer, Result
from .speech import shapes_from_phones


class PhonemeRecognizer(Recognizer):
    """Phones recognised from the sound alone (no text) become mouth shapes."""

    name = "phoneme"

    def run(self, mono, rate, fps, settings, job, *, text=None) -> Result:
        job.step(0.0)
        pcm = sphinx.prepare(mono, rate)
        job.step(0.1)
        segs = sphinx.recognise_phones(
            pcm, lambda f: job.step(0.1 + 0.8 * f), lw=float(settings["language_weight"])
        )
        job.step(0.9)
        phones = [(s.phone, s.start, s.end) for s in segs]
        return Result(shapes_from_phones(phones, mono, rate, fps, settings))
