"""The phoneme recognizer: PocketSphinx's acoustic model -> phones -> mouth shapes.

Two decodings (the ``decoding`` setting):

- ``posterior`` (the default): the acoustic model's senone scores (computed here,
  :mod:`.gmm_scoring`, on PocketSphinx's features, each cepstrum's spread over the
  sound brought ``spread`` of the way to the model's) drive a phone loop whose
  forward-backward pass gives each 10 ms the probability of every phone
  (:mod:`.phone_loop`); each animation frame takes the shape most probably seen,
  its probabilities added to by ``neighbours`` times those of the frames beside it.
  With ``adaptation on`` (the default) a first pass adapts the model's means to
  the voice (unsupervised MLLR), then scales its variances to the voice, and the
  sound is scored again.  Where the bilabials' summed probability (with
  ``closure_classifier on``, averaged with a small trained lips-closed
  classifier's, :mod:`.lip_closure`) peaks, rising by ``closure_rise`` or more,
  and no closed shape is within a frame, the peak's frame is closed: a P, B or
  M is often heard as another stop or nasal, yet its closure is the most visible
  lip-sync error when it is missing.
- ``best_path``: PocketSphinx's allphone search, one best phone sequence, each frame
  the shape of the phone covering most of it.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from soundsync_tui.model.timing import frames_in

from . import sphinx, sphinx_model
from .base import Recognizer, Result
from .gmm_scoring import Scorer, as_scores, features, scorer_for
from .lip_closure import closed_probability
from .phone_loop import LoopSettings, PhoneLoop, TrigramLoop, bigram, trigram
from .pieces import cut_points
from .rules import CLOSED, Rules
from .shape_posteriors import choose, closure_peaks, frame_posteriors, with_closures
from .shapes import SHAPE_SETS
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
    tmat = sphinx_model.transition_matrices(folder)
    if settings.trigram:
        return TrigramLoop(
            phones, tmat, lm, trigram(sphinx.phone_lm_path(), phones.names), settings
        )
    return PhoneLoop(phones, tmat, lm, settings)


def loop_of(settings) -> PhoneLoop:
    """The phone loop the recognizer's ``settings`` ask for."""
    return _loop(
        LoopSettings(
            acoustic_scale=float(settings["acoustic_scale"]),
            language_weight=float(settings["language_weight"]),
            trigram=str(settings.get("phone_model", "trigram")) == "trigram",
        )
    )


def _scorer() -> Scorer:
    return scorer_for(sphinx.model_dir())


CLOSURE_RISE = 0.25  # the setting's default (chosen on the tuning corpora, bench/RESULTS.md)
NEIGHBOURS = 0.4  # the setting's default (chosen on the tuning corpus, bench/RESULTS.md)
SPREAD = 0.625  # the setting's default (chosen likewise)
ADAPTATION_PRIOR = 75.0  # frames' worth of evidence that the voice needs no transform
VARIANCE_PRIOR = 75.0  # frames' worth of evidence that the model's variances fit the voice


def posteriors_of(
    cepstra: np.ndarray, loop: PhoneLoop, adapt: bool, tick, check, spread: float = SPREAD
) -> np.ndarray:
    """``(frames, phones)`` posteriors of one piece from its cepstra
    (``sphinx.cepstra``): features (their spread brought ``spread`` of the way to
    the model's, :meth:`.gmm_scoring.Scorer.spread_factors`), senone scores, and
    (``adapt``) a second scoring with the model adapted to this voice.  ``tick``
    gets the fraction done; ``check`` may raise to cancel.

    The quiet added around the piece (``sphinx.PAD``) is made into features with
    the rest (it is in the cepstral mean), but only its inner ``PAD_KEPT`` frames
    are scored and decoded: the frames outside are silence, and so given."""
    scorer = _scorer()
    feats = features(cepstra, scorer.spread_factors(cepstra, spread))
    lo, hi = _decoded_frames(len(cepstra))
    feats = [f[lo:hi] for f in feats]
    first = 0.4 if adapt else 0.8
    kept: list = []
    loglik = scorer.score(feats, tick=lambda f: tick(first * f), kept=kept if adapt else None)
    if adapt and len(feats[0]):
        states = loop.state_posteriors(as_scores(loglik), check)
        adapted = scorer.adapt(feats, states, ADAPTATION_PRIOR, kept, VARIANCE_PRIOR)
        tick(0.5)
        loglik = scorer.score(feats, adapted, tick=lambda f: tick(0.5 + 0.4 * f))
    post = np.zeros((len(cepstra), len(loop.phones.names)))
    post[:, loop.phones.names.index("SIL")] = 1.0
    post[lo:hi] = loop.posteriors(as_scores(loglik), check)
    tick(1.0)
    return post


PAD_KEPT = 15  # frames of the added quiet decoded each side (the loop starts and ends in it)


def _decoded_frames(frames: int) -> tuple[int, int]:
    """The frames of a piece's cepstra that are scored and decoded."""
    edge = max(0, int(round(sphinx.PAD / sphinx.FRAME)) - PAD_KEPT)
    return (edge, frames - edge) if frames - 2 * edge >= 2 * PAD_KEPT else (0, frames)


def shape_probabilities(
    mono, rate, fps, settings, job, start: float, span: float
) -> tuple[np.ndarray, np.ndarray]:
    """``(frames, shapes)``: how probably each animation frame shows each shape (of
    the ``shapes`` setting), from the phone posteriors, piece by piece; and the
    frames where the bilabials' probability peaks by ``closure_rise`` or more
    (:func:`.shape_posteriors.closure_peaks`)."""
    loop = loop_of(settings)
    adapt = str(settings.get("adaptation", "on")) == "on"
    spread = float(settings.get("spread", SPREAD))
    shape_set = Rules.from_settings(settings).shape_set
    n = frames_in(len(mono), fps, rate)
    names = loop.phones.names
    rise = float(settings.get("closure_rise", CLOSURE_RISE))
    out = np.zeros((n, len(SHAPE_SETS[shape_set][1])))
    peaks = []
    classifier = str(settings.get("closure_classifier", "on")) == "on"
    for a, _b, pcm, tick in _pieces(mono, rate, settings, job, start, span):
        cepstra = sphinx.cepstra(pcm)
        post = posteriors_of(cepstra, loop, adapt, tick, job.check, spread)
        times = a / rate + np.arange(len(post)) * sphinx.FRAME + sphinx.SHIFT
        out += frame_posteriors(post, names, shape_set, times, fps, n)
        closed = closed_probability(cepstra, post, names) if classifier and rise <= 1 else None
        peaks.append(closure_peaks(post, names, times, fps, n, rise, closed))
    return out, np.unique(np.concatenate(peaks)) if peaks else np.zeros(0, dtype=np.int64)


def decided_frames(probs: np.ndarray, peaks: np.ndarray, settings) -> list[str]:
    """Each animation frame's shape from :func:`shape_probabilities`' output: the
    most probable with the ``neighbours`` setting's share of the frames beside it
    (:func:`.shape_posteriors.choose`), then closed at each closure peak with no
    closed shape within a frame."""
    shape_set = Rules.from_settings(settings).shape_set
    closed = CLOSED[shape_set]
    weight = float(settings.get("neighbours", NEIGHBOURS))
    return with_closures(choose(probs, shape_set, weight, closed), peaks, closed)


class PhonemeRecognizer(Recognizer):
    """Phones recognised from the sound alone (no text) become mouth shapes."""

    name = "phoneme"

    def run(self, mono, rate, fps, settings, job, *, text=None) -> Result:
        job.step(0.0)
        if str(settings.get("decoding", "posterior")) == "best_path":
            segs = free_phones(mono, rate, settings, job, 0.05, 0.85)
            phones = [(s.phone, s.start, s.end) for s in segs]
            return Result(shapes_from_phones(phones, mono, rate, fps, settings, job.reference))
        probs, peaks = shape_probabilities(mono, rate, fps, settings, job, 0.05, 0.85)
        frames = decided_frames(probs, peaks, settings)
        return Result(shapes_from_frames(frames, mono, rate, fps, settings, job.reference))
