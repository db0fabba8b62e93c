"""The phoneme recognizer's evidence per piece, cached, and its decision replayed.

Tuning the closure decision (and training the lips-closed classifier,
``train_closures.py``) needs each utterance's phone posteriors and cepstra many
times; computing them is the slow part of the recognizer.  ``evidence`` runs the
recognizer's own steps once per utterance (the default settings) and keeps, per
piece, the offset, the cepstra and the phone posteriors; ``replay`` makes the
recognizer's matches from them with a given decision, exactly as
``PhonemeRecognizer.run`` does.  The cache (``CACHE``, one file per corpus)
is keyed by the code (:func:`code_version`, a hash of the package's
``recognizers`` sources and configs and of the evaluation modules that make the
evidence and the classifiers): a change there makes new files, so evidence made
by older code (a phone loop since changed, a corpus since grown) is never replayed.
"""

from __future__ import annotations

import hashlib
import pickle
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from soundsync_tui.recognizers import phoneme, sphinx
from soundsync_tui.recognizers.phone_loop import LoopSettings
from soundsync_tui.recognizers.shapes import SHAPE_SETS, normalise_phone, phone_shapes

from .espeak import segment_arpabet

SETTINGS = {
    "silence_db": -38.0,
    "acoustic_scale": 0.12,
    "language_weight": 0.8,
    "adaptation": "on",
    "shapes": "rhubarb",
    "spread": phoneme.SPREAD,
    "phone_model": "trigram",
}
CACHE = Path("/tmp/soundsync_closures_cache")


# the evaluation's own modules whose code decides what is cached: the corpora and
# their synthesis (the evidence), the classifier's training (the LOVO caches)
_MADE_BY = (
    "closure_cache.py",
    "corpus.py",
    "espeak.py",
    "festival.py",
    "pooled.py",
    "reverberant.py",
    "train_closures.py",
)


def code_version() -> str:
    """A short hash of the recognizers' sources and configs and of the evaluation
    modules that make what is cached (``_MADE_BY``): part of every cache file's name."""
    folder = Path(phoneme.__file__).parent
    here = Path(__file__).parent
    digest = hashlib.sha1()
    paths = [*folder.glob("*.py"), *folder.glob("*.config")]
    for path in sorted(paths) + [here / name for name in _MADE_BY]:
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:10]


class _Job:
    reference = None

    def step(self, fraction):
        pass

    def check(self):
        pass


@dataclass
class Piece:
    offset: float  # seconds from the sound's start
    cepstra: np.ndarray  # (frames, 13) before normalisation
    post: np.ndarray  # (frames, phones)


@dataclass
class Item:
    utt: object  # the Utterance (samples, rate, phonemes)
    voice: str
    pieces: list


def pieces_of(mono, rate, settings=SETTINGS) -> list[Piece]:
    loop = phoneme.loop_of(settings)
    out = []
    for a, _b, pcm, tick in phoneme._pieces(mono, rate, settings, _Job(), 0.0, 1.0):
        cep = sphinx.cepstra(pcm)
        post = phoneme.posteriors_of(cep, loop, True, tick, lambda: None, float(settings["spread"]))
        out.append(Piece(a / rate, cep, post))
    return out


def evidence(family: str, corpus: str, settings=SETTINGS) -> list[Item]:
    """The cached evidence of every utterance of ``family``'s ``corpus`` (one file
    per corpus, ``spread``, ``phone_model`` and :func:`code_version`)."""
    from .corpus import speak, voice_of

    CACHE.mkdir(exist_ok=True)
    model = settings.get("phone_model", "trigram")
    spread = float(settings["spread"])
    path = CACHE / f"{family}_{corpus}_spread{spread:g}_{model}_{code_version()}.pkl"
    if path.exists():
        return pickle.loads(path.read_bytes())
    utts = speak(family, corpus)
    items = [
        Item(u, voice_of(family, corpus, i), pieces_of(u.samples, u.rate, settings))
        for i, u in enumerate(utts)
    ]
    path.write_bytes(pickle.dumps(items))
    return items


def phone_names() -> tuple[str, ...]:
    return phoneme._loop(LoopSettings(acoustic_scale=0.12, language_weight=0.8)).phones.names


def times_of(piece: Piece) -> np.ndarray:
    return piece.offset + np.arange(len(piece.post)) * sphinx.FRAME + sphinx.SHIFT


def truth_labels(
    utt, times: np.ndarray, shape_set: str = "rhubarb"
) -> tuple[np.ndarray, np.ndarray]:
    """Per 10 ms frame at ``times``: the index of the true shape (-1 outside any
    phone) and whether the truth is a bilabial (P, B, M) there."""
    table, shapes = SHAPE_SETS[shape_set]
    phones = [segment_arpabet(p) for p in utt.phonemes]
    sh = phone_shapes(phones, table, "X")
    starts = np.array([p.start for p in utt.phonemes])
    ends = np.array([p.end for p in utt.phonemes])
    j = np.searchsorted(ends, times, side="right")
    inside = (j < len(ends)) & (starts[np.minimum(j, len(ends) - 1)] <= times)
    jj = np.minimum(j, len(ends) - 1)
    shape = np.array([shapes.index(sh[k]) for k in jj])
    shape = np.where(inside, shape, -1)
    bil = np.array([normalise_phone(phones[k]) in ("P", "B", "M") for k in jj]) & inside
    return shape, bil
