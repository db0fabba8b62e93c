"""Reverberant copies of the lips-closed classifier's training speech: the classifier
has heard rooms.

Most of the closures the pooled espeak set loses are in the espeak variants with an
echo: en-us+f4 and +m2 (``echo 130 15``) lose 95 of the 143 (session 13). The echo
fills a closure's quiet gap with the vowel before it, and a room does the same to a
recording. Each utterance of the classifier's training corpora
(``train_closures.TUNING`` and ``TRAINING``) is convolved once with a synthetic room
impulse response (:func:`room_response`), seeded by its index. The copy's evidence
is made by the recognizer's own steps and cached beside the corpora's.

The copies count as their voice, so in ``lovo_models`` a voice's model is fitted
without its copies too. They are never scored.

Tried in session 13 (bench/RESULTS.md): espeak showed 20 to 60 more closures at
equal false runs, and Festival lost 0.2 to 0.7 points. Shipped since session 14
(``train_closures``): a copy's frames weigh half its dry frames', and the classifier
is an ensemble of three fits; on the pooled check espeak shows 34 more closures with
26 fewer false runs, and Festival keeps its closures and its accuracy.
"""

from __future__ import annotations

import dataclasses
import hashlib
import pickle

import numpy as np

from .closure_cache import CACHE, SETTINGS, Item, code_version, pieces_of

RT60 = (0.2, 0.6)  # seconds for the tail to fall by 60 dB, drawn uniformly
DRR_DB = (8.0, 16.0)  # the direct sound's energy over the tail's, dB, drawn uniformly
ONSET = 0.005  # seconds of nothing between the direct sound and the tail
PEAK = 0.99  # a copy louder than this is scaled down to it


def room_response(rate: int, rng: np.random.Generator, rt60=RT60, drr_db=DRR_DB) -> np.ndarray:
    """A room's impulse response. It starts with the direct sound (1 at sample 0).
    From ``ONSET`` comes a tail of Gaussian noise that falls by 60 dB in the drawn
    RT60, and its energy is the drawn DRR below the direct sound's."""
    rt = rng.uniform(*rt60)
    drr = rng.uniform(*drr_db)
    n = max(2, int(rt * rate))
    t = np.arange(n) / rate
    h = rng.normal(size=n) * 10 ** (-3 * t / rt)
    h[: max(1, int(ONSET * rate))] = 0.0
    h *= np.sqrt(10 ** (-drr / 10) / (h**2).sum())
    h[0] = 1.0
    return h


def reverberate(samples: np.ndarray, rate: int, rng: np.random.Generator) -> np.ndarray:
    """``samples`` (float, mono) heard in a room drawn from ``rng``: the same length,
    float32, scaled down to ``PEAK`` if it would go beyond it."""
    from scipy.signal import fftconvolve

    wet = fftconvolve(np.asarray(samples, dtype=np.float64), room_response(rate, rng))
    wet = wet[: len(samples)]
    return (wet / max(1.0, np.abs(wet).max(initial=0.0) / PEAK)).astype(np.float32)


def copies(items: list, settings=SETTINGS) -> list[Item]:
    """The reverberant copy of each of ``items`` (``closure_cache.Item``; copy ``i``
    heard in the room drawn from seed ``1000 + i``), with its evidence. They are
    cached under a name made from the items' voices and texts, the settings and
    :func:`code_version`."""
    key = hashlib.sha1(repr([(it.voice, it.utt.text) for it in items]).encode()).hexdigest()[:8]
    spread, model = float(settings["spread"]), settings.get("phone_model", "trigram")
    path = CACHE / f"reverberant_{key}_spread{spread:g}_{model}_{code_version()}.pkl"
    if path.exists():
        return pickle.loads(path.read_bytes())
    out = []
    for i, it in enumerate(items):
        u = it.utt
        wet = reverberate(u.samples, u.rate, np.random.default_rng(1000 + i))
        out.append(
            Item(dataclasses.replace(u, samples=wet), it.voice, pieces_of(wet, u.rate, settings))
        )
    CACHE.mkdir(exist_ok=True)
    path.write_bytes(pickle.dumps(out))
    return out
