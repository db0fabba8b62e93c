"""The phoneme recognizer: PocketSphinx's acoustic model -> phones -> mouth shapes.

Two decodings (the ``decoding`` setting):

- ``posterior`` (the default): the acoustic model's senone scores drive a phone
  loop whose forward-backward pass gives each 10 ms the probability of every phone
  (:mod:`.phone_loop`); each animation frame takes the shape most probably seen.
- ``best_path``: PocketSphinx's allphone search, one best phone sequence, each frame
  the shape of the phone covering most of it.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from soundsync_tui.model.timing import frames_in

from . import sphinx, sphinx_model
from .base import Recognizer, Result
from .phone_loop import LoopSettings, PhoneLoop, bigram
from .pieces import cut_points
from .rules import Rules
from .shape_posteriors import frame_posteriors, most_probable
from .speech import shapes_from_frames, shapes_from_phones


def free_phones(mono, rate, settings, job, start: float, span: float):
    """Phone recognition over the whole sound, piece by piece (cut at pauses), as
    ``PhoneSegment`` in seconds from the sound's start; progress from ``start`` to
    ``start + span``."""
    out = []
    for a, _b, pcm, tick in _pieces(mono, rate, settings, job, start, span):
        offset = a / rate
        for seg in sphinx.recognise_phones(pcm, tick, lw=float(settings["language_weight"])):
            out.append(
                sphinx.PhoneSegment(seg.phone, seg.start + offset, seg.end + offset, seg.score)
            )
    return out


def _pieces(mono, rate, settings, job, start, span):
    """``(first sample, end sample, pcm, tick)`` of each piece the sound is cut into."""
    pieces = cut_points(mono, rate, silence_db=float(settings["silence_db"]))
    total = max(1, len(mono))
    for a, b in pieces:
        done = a / total

        def tick(f, done=done, a=a, b=b):
            job.step(start + span * (done + f * (b - a) / total))

        yield a, b, sphinx.prepare(mono[a:b], rate), tick


@lru_cache(maxsize=4)
def _loop(settings: LoopSettings) -> PhoneLoop:
    folder = sphinx.model_dir()
    phones = sphinx_model.base_phones(folder)
    lm = bigram(sphinx.phone_lm_path(), phones.names)
    return PhoneLoop(phones, sphinx_model.transition_matrices(folder), lm, settings)


def shape_probabilities(mono, rate, fps, settings, job, start: float, span: float) -> np.ndarray:
    """``(frames, shapes)``: how probably each animation frame shows each shape (of
    the ``shapes`` setting), from the phone posteriors, piece by piece."""
    loop = _loop(
        LoopSettings(
            acoustic_scale=float(settings["acoustic_scale"]),
            language_weight=float(settings["language_weight"]),
        )
    )
    shape_set = Rules.from_settings(settings).shape_set
    n = frames_in(len(mono), fps, rate)
    out = None
    for a, _b, pcm, tick in _pieces(mono, rate, settings, job, start, span):
        scores = sphinx.senone_scores(pcm, tick)
        post = loop.posteriors(scores, job.check)
        times = a / rate + np.arange(len(post)) * sphinx.FRAME + sphinx.SHIFT
        part = frame_posteriors(post, loop.phones.names, shape_set, times, fps, n)
        out = part if out is None else out + part
    return (
        out
        if out is not None
        else frame_posteriors(
            np.zeros((0, len(loop.phones.names))), loop.phones.names, shape_set, np.zeros(0), fps, n
        )
    )


class PhonemeRecognizer(Recognizer):
    """Phones recognised from the sound alone (no text) become mouth shapes."""

    name = "phoneme"

    def run(self, mono, rate, fps, settings, job, *, text=None) -> Result:
        job.step(0.0)
        if str(settings.get("decoding", "posterior")) == "best_path":
            segs = free_phones(mono, rate, settings, job, 0.05, 0.85)
            phones = [(s.phone, s.start, s.end) for s in segs]
            return Result(shapes_from_phones(phones, mono, rate, fps, settings))
        probs = shape_probabilities(mono, rate, fps, settings, job, 0.05, 0.85)
        frames = most_probable(probs, Rules.from_settings(settings).shape_set)
        return Result(shapes_from_frames(frames, mono, rate, fps, settings))
