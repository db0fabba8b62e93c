"""PocketSphinx (5.x, en-us model shipped in the wheel): phone recognition and
forced alignment, returning timed phone segments.

Decoders are made once per process and configuration, and reused.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
import threading
from contextlib import contextmanager
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from . import sphinx_feed, sphinx_model
from .base import RecognizerError
from .shapes import normalise_phone
from .signal import resample, to_pcm16
from .sphinx_search import phone_search

RATE = 16000
FRAME = 0.01  # PocketSphinx's feature frame (100 per second)

_lock = threading.Lock()


@dataclass(frozen=True)
class PhoneSegment:
    """A phone (ARPAbet, ``SIL`` for silence) from ``start`` to ``end`` seconds."""

    phone: str
    start: float
    end: float
    score: float = 0.0  # acoustic log-likelihood, PocketSphinx's log units (base 1.0001)


@dataclass(frozen=True)
class WordSegment:
    """A word as aligned, with its phones."""

    word: str
    start: float
    end: float
    phones: tuple[PhoneSegment, ...]
    score: float = 0.0


@lru_cache(maxsize=1)
def _model_path() -> str:
    try:
        from pocketsphinx import get_model_path
    except ImportError as exc:  # pragma: no cover - declared dependency
        raise RecognizerError(f"pocketsphinx is not installed: {exc}") from exc
    return get_model_path()


@lru_cache(maxsize=8)
def _decoder(kind: str, options: tuple[tuple[str, object], ...]):
    from pocketsphinx import Decoder

    mp = _model_path()
    base = {"hmm": f"{mp}/en-us/en-us", "loglevel": "FATAL", "lm": None}
    if kind == "allphone":
        base["allphone"] = f"{mp}/en-us/en-us-phone.lm.bin"
    else:
        base["dict"] = f"{mp}/en-us/cmudict-en-us.dict"
    base.update(dict(options))
    try:
        decoder = Decoder(**base)
    except (RuntimeError, ValueError) as exc:
        raise RecognizerError(f"PocketSphinx could not start: {exc}") from exc
    _initial_cmn[id(decoder)] = decoder.get_cmn()
    _layouts[id(decoder)] = sphinx_feed.Layout.of(decoder.config)
    return decoder


_initial_cmn: dict[int, str] = {}
_layouts: dict[int, sphinx_feed.Layout | None] = {}


PAD = 0.25  # seconds of quiet added before and after, so the decoder can open and close
# Feature frame t is computed from a 25.6 ms window starting at t * 10 ms; a sound that
# starts "at frame t" starts about the window's middle.  Reported times are shifted by
# this, less the padding.
SHIFT = 0.0128 - PAD


def prepare(mono: np.ndarray, rate: int) -> bytes:
    """Mono float samples at any rate as 16 kHz 16-bit PCM for PocketSphinx, with
    ``PAD`` seconds of quiet before and after (times are reported without it).

    Faint noise (a few 16-bit steps) is added throughout: PocketSphinx's live
    normaliser leaves frames of digital silence (edited-in pauses, synthetic
    speech) un-normalised, which would make them unlike anything in its model.
    """
    x = resample(mono, rate, RATE).astype(np.float32)
    pad = np.zeros(int(PAD * RATE), dtype=np.float32)
    x = np.concatenate([pad, x, pad])
    x += np.random.default_rng(0).normal(0.0, 1e-4, len(x)).astype(np.float32)
    return to_pcm16(x)


STEP = RATE  # bytes of PCM fed at a time: half a second (16-bit samples)


# A decoder used only for its front end (the cepstral mean, the cepstra) still
# searches the features when the utterance ends; its result is not used.  These make
# that search cheap: beams so narrow that hardly any state is kept, one Gaussian per
# codebook (``topn``) and the full codebook search on one frame in a thousand
# (``ds``).  Both settings belong to the acoustic scoring only, after the features
# (and their mean) are made, so the mean and the cepstra are what any decoder
# computes (tested).
FRONT_END_ONLY: tuple[tuple[str, object], ...] = (
    ("beam", 1e-2),
    ("ds", 1000),
    ("pbeam", 1e-2),
    ("topn", 1),
    ("wbeam", 1e-2),
)


@lru_cache(maxsize=4)
def _front_end(pcm: bytes) -> tuple[np.ndarray, str]:
    """PocketSphinx's front end over ``pcm`` once: its cepstra (``(frames, 13)``
    float32, read-only, before normalisation) and its cepstral mean taken as one
    whole utterance (PocketSphinx's batch normalisation, as ``Decoder.set_cmn``
    takes it), by a decoder used only for its front end (``FRONT_END_ONLY``).  Kept
    for the last few sounds (dialog decodes each piece up to four times, each fed
    these cepstra: :mod:`.sphinx_feed`).  Call with ``_lock`` held."""
    folder = _score_dir(os.getpid(), "features")
    decoder = _decoder("allphone", tuple(sorted((*FRONT_END_ONLY, ("mfclogdir", folder)))))
    with _logging_into(folder):
        mean = cmn_with(decoder, pcm)
        log = _the_log(folder, ".mfc", "features")
        cepstra = sphinx_model.read_cepstra(log).astype(np.float32)
    cepstra.flags.writeable = False
    return cepstra, mean


def cmn_with(decoder, pcm: bytes) -> str:
    """The cepstral mean of ``pcm`` as one whole utterance, measured by ``decoder``'s
    front end (:func:`_front_end`'s, or another's to compare).  Call with ``_lock``
    held."""
    decoder.reinit_feat()
    decoder.set_cmn(_initial_cmn[id(decoder)])
    decoder.start_utt()
    try:
        decoder.process_raw(pcm, no_search=True, full_utt=True)
        return decoder.get_cmn()
    finally:
        decoder.end_utt()


def _decode(decoder, pcm: bytes, tick=None, *, samples: bool = False) -> None:
    """Decode ``pcm`` fed in half-second steps, calling ``tick(fraction)`` after each
    (``tick`` may raise to cancel: the utterance is closed and the exception
    passed on).

    The features are normalised over the whole sound, as PocketSphinx does when
    given a whole utterance (markedly more accurate on short lines than its live
    normalisation): the utterance's cepstral mean is measured first (a cheap pass,
    which also keeps the cepstra: :func:`_front_end`) and set again before every
    step, so the live normaliser never drifts from it.  Each step is given those
    cepstra (:mod:`.sphinx_feed`: the same features as its samples would make).
    The feature extraction starts afresh every time, so a sound's result does not
    depend on what was decoded before.  ``samples``: give the steps the samples
    instead (the front end run again).
    """
    cepstra, mean = _front_end(pcm)
    layout = None if samples else _layouts.get(id(decoder))
    steps = sphinx_feed.blocks(layout, cepstra, len(pcm) // 2, STEP // 2)
    decoder.reinit_feat()
    decoder.start_utt()
    try:
        for n, i in enumerate(range(0, len(pcm), STEP)):
            decoder.set_cmn(mean)
            if steps is None:
                decoder.process_raw(pcm[i : i + STEP], full_utt=False)
            else:
                for block in steps[n]:
                    decoder.process_cep(block, full_utt=False)
            if tick is not None:
                tick(min(1.0, (i + STEP) / len(pcm)))
    except BaseException:
        try:  # closing a half-decoded alignment fails; the cancel is what counts
            decoder.end_utt()
        except RuntimeError:
            pass
        raise
    decoder.end_utt()


def recognise_phones(
    pcm: bytes, tick=None, *, beside: dict | None = None, **options
) -> list[PhoneSegment]:
    """Phone recognition (allphone search with the phone language model).

    Parameters
    ----------
    pcm : bytes
        From :func:`prepare`.
    tick : callable, optional
        Called with the fraction done; may raise to cancel.
    beside : dict, optional
        The options of an alignment (:func:`align_words`): the phone search is then
        made in that alignment's decoder (:func:`.sphinx_search.phone_search`), which shares its
        acoustic model; the phones are the same.
    **options
        PocketSphinx configuration of the search (``lw``, ``beam``, ``pbeam``).
    """
    if not pcm:
        return []
    key = tuple(sorted(options.items()))
    with _lock:
        if beside is None:
            decoder = _decoder("allphone", key)
        else:
            decoder = _decoder("align", tuple(sorted(beside.items())))
            decoder.activate_search(phone_search(decoder, key, phone_lm_path()))
        _decode(decoder, pcm, tick)
        segs = [(s.word, s.start_frame, s.end_frame, s.ascore) for s in decoder.seg()]
    return [
        PhoneSegment(
            normalise_phone(w),
            a * FRAME + SHIFT,
            (b + 1) * FRAME + SHIFT,
            log_score(p),
        )
        for w, a, b, p in segs
    ]


_LOG_BASE = math.log(1.0001)  # Segment.ascore is 1.0001 ** score


def model_dir() -> str:
    """The en-us acoustic model's directory."""
    return f"{_model_path()}/en-us/en-us"


def phone_lm_path() -> str:
    return f"{_model_path()}/en-us/en-us-phone.lm.bin"


@lru_cache(maxsize=4)
def _score_dir(pid: int, what: str = "senones") -> str:
    """A folder name of this process's own for PocketSphinx's logs (``what``: one
    for each kind of log, as the features are logged within a decode that logs its
    senone scores): made afresh for each decode and removed after it (so a pool
    worker that ends without running exit handlers leaves nothing behind).  In
    memory (``/dev/shm``) where there is such a folder: on a disk, making and
    removing a folder for each sound cost milliseconds (ext4: 3.6 ms, tmpfs 0.14)."""
    memory = MEMORY_DIR if os.path.isdir(MEMORY_DIR) and os.access(MEMORY_DIR, os.W_OK) else None
    path = tempfile.mkdtemp(prefix=f"soundsync-{what}-", dir=memory)
    os.rmdir(path)
    return path


MEMORY_DIR = "/dev/shm"  # a RAM-backed folder (Linux)


@contextmanager
def _logging_into(folder: str):
    """The log folder made for one decode and removed after it (call with ``_lock``)."""
    os.mkdir(folder, 0o700)
    try:
        yield
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def _the_log(folder: str, suffix: str, what: str) -> Path:
    logs = [e.path for e in os.scandir(folder) if e.name.endswith(suffix)]
    if len(logs) != 1:
        raise RecognizerError(f"PocketSphinx wrote no {what}")
    return Path(logs[0])


def senone_scores(pcm: bytes, tick=None, **options) -> np.ndarray:
    """PocketSphinx's own per-frame senone scores over ``pcm`` (from
    :func:`prepare`), as :func:`sphinx_model.read_senone_log` returns them; frame
    ``t`` is centred at ``t * FRAME + SHIFT`` seconds.  (The recognizers score the
    senones themselves, :mod:`.gmm_scoring`; these check that scoring.)

    PocketSphinx scores the senones while it runs its allphone search and logs
    them to a file (``senlogdir``), which is read back and removed.  ``tick`` as
    for :func:`recognise_phones`.
    """
    if not pcm:
        return np.zeros((0, 0), dtype=np.int32)
    folder = _score_dir(os.getpid())
    decoder = _decoder("allphone", tuple(sorted({**options, "senlogdir": folder}.items())))
    with _lock, _logging_into(folder):
        # given the samples: fed the cepstra, PocketSphinx would also log the last
        # frames, which it scores after closing the log when the samples end
        _decode(decoder, pcm, tick, samples=True)
        return sphinx_model.read_senone_log(_the_log(folder, ".sen", "senone scores"))


def cepstra(pcm: bytes) -> np.ndarray:
    """PocketSphinx's front end over ``pcm`` (from :func:`prepare`): ``(frames, 13)``
    cepstra before normalisation, frame ``t`` centred at ``t * FRAME + SHIFT``
    seconds (:func:`_front_end`'s, as float64)."""
    if not pcm:
        return np.zeros((0, 13))
    with _lock:
        return _front_end(pcm)[0].astype(np.float64)


def has_word(word: str, **options) -> bool:
    """Whether the pronouncing dictionary knows ``word``."""
    decoder = _decoder("align", tuple(sorted(options.items())))
    with _lock:
        return decoder.lookup_word(word) is not None


def word_times(
    pcm: bytes, words: list[str], tick=None, **options
) -> list[tuple[str, float, float]]:
    """Word-level forced alignment only (the first pass of
    :func:`.forced_alignment.align_words`): ``(word, start, end)`` of the words and
    pauses, or an empty list when it fails (``tick`` as for :func:`recognise_phones`)."""
    if not pcm or not words:
        return []
    with word_pass(pcm, words, tick, **options) as done:
        segs = None if done is None else done.decoder.seg()
        if segs is None:
            return []
        return [
            (s.word.split("(")[0], s.start_frame * FRAME + SHIFT, (s.end_frame + 1) * FRAME + SHIFT)
            for s in segs
        ]


@dataclass(frozen=True)
class WordPass:
    """A word-level alignment made by :func:`word_pass`; use it only inside that
    ``with`` block (the decoders' lock is held there)."""

    decoder: Any  # the align decoder, after its word pass over ``pcm``
    pcm: bytes

    def cepstra(self) -> np.ndarray:
        """The sound's cepstra as the pass saw them (``(frames, 13)`` float32,
        read-only, before normalisation)."""
        return _front_end(self.pcm)[0]

    def again(self) -> None:
        """Decode the sound once more in the same decoder (after
        ``decoder.set_alignment()``: PocketSphinx's own state-level pass)."""
        _decode(self.decoder, self.pcm)


@contextmanager
def word_pass(pcm: bytes, words: list[str], tick=None, **options):
    """PocketSphinx's word-level forced alignment of ``words`` to ``pcm`` in the
    align decoder of these ``options``: yields a :class:`WordPass` with the lock
    held, or ``None`` when PocketSphinx fails the alignment (``tick`` as for
    :func:`recognise_phones`; what it raises is passed on)."""
    decoder = _decoder("align", tuple(sorted(options.items())))
    with _lock:
        try:
            decoder.set_align_text(" ".join(words))
            _decode(decoder, pcm, tick)
        except RuntimeError:
            yield None
            return
        yield WordPass(decoder, pcm)


def log_score(ascore: float) -> float:
    """A PocketSphinx segment's ``ascore`` (``1.0001 ** score``) as its log score."""
    return math.log(max(ascore, 1e-300)) / _LOG_BASE


def shifted(word: WordSegment, offset: float) -> WordSegment:
    """``word`` with its times (and its phones') moved by ``offset`` seconds."""
    phones = tuple(
        PhoneSegment(p.phone, p.start + offset, p.end + offset, p.score) for p in word.phones
    )
    return WordSegment(word.word, word.start + offset, word.end + offset, phones, word.score)


def add_word(word: str, phones: list[str], **options) -> None:
    """Teach the alignment decoder (of these ``options``) a pronunciation."""
    decoder = _decoder("align", tuple(sorted(options.items())))
    with _lock:
        decoder.add_word(word, " ".join(phones), True)
