"""Speech with exactly known phone timings, synthesised by CMU Flite (libflite).

The third voice family, in neither espeak-ng nor Festival, and held out: no
tuning corpus uses it (``corpus.FAMILIES["flite"]`` has only the benchmark).
Debian's ``libflite1`` 2.2 (installed with ``flite``) ships the English voices
``kal`` and ``kal16`` (diphone concatenation, 8 and 16 kHz), ``awb``, ``rms``
and ``slt`` (clustergen, statistical parametric voices trained on the CMU
ARCTIC recordings of three speakers; 16 kHz) and ``awb_time`` (talking clock
only).  The library is read through ``ctypes`` (no headers, no compiled code):
``flite_synth_text`` returns the utterance, whose ``Segment`` relation gives
each segment's name and end time (the ground truth) and ``utt_wave`` its
waveform; the ``Word`` relation gives each word's token and the end of the
segment before its first phone (the word's start).

All the voices use the ``us`` phoneset of ``libflite_usenglish`` (read from the
library by ``phoneset()``): the same 50 names as Festival's ``radio`` phoneset
(lower-case ARPAbet, with ``ax``, ``axr``, ``dx``, ``el``, ``em``, ``en``,
``hv``, ``nx`` and the silences ``pau``, ``h#``, ``brth``), mapped to ARPAbet as
``festival.py`` maps them.

libflite keeps global state, so calls are serialised with a lock.  The clustergen
voices draw their unvoiced excitation from the C library's ``rand()``, so the same
sentence would sound a little different each time it is spoken in a process; each
synthesis first seeds ``rand()`` (``srand``) from the voice and the text, so a
sentence's samples depend on nothing spoken before it.  (This resets the process's
``rand()`` sequence; nothing else here uses it.)
"""

from __future__ import annotations

import ctypes
import ctypes.util
import threading
import zlib

import numpy as np

from .espeak import Utterance
from .festival import FESTIVAL_TO_ARPABET, RawUtterance
from .festival import to_utterance as _segments_to_utterance

VOICES = ("kal16", "awb", "rms", "slt")
INSTALL = "apt-get install flite libflite1"

# Flite's us phoneset has exactly the names of Festival's radio phoneset (checked in
# the tests against the phoneset read from libflite_usenglish).
FLITE_TO_ARPABET: dict[str, str] = dict(FESTIVAL_TO_ARPABET)

_P = ctypes.c_void_p


class FliteUnavailable(RuntimeError):
    """libflite (or one of its voices) is not installed or failed."""


class _Wave(ctypes.Structure):  # cst_wave.h
    _fields_ = [
        ("type", ctypes.c_char_p),
        ("sample_rate", ctypes.c_int),
        ("num_samples", ctypes.c_int),
        ("num_channels", ctypes.c_int),
        ("samples", ctypes.POINTER(ctypes.c_short)),
    ]


class _Phoneset(ctypes.Structure):  # cst_phoneset.h, its leading fields
    _fields_ = [
        ("name", ctypes.c_char_p),
        ("featnames", _P),
        ("featvals", _P),
        ("phonenames", ctypes.POINTER(ctypes.c_char_p)),
        ("silence", ctypes.c_char_p),
        ("num_phones", ctypes.c_int),
    ]


def _load(name: str) -> ctypes.CDLL:
    found = ctypes.util.find_library(name)
    if found is None:
        raise FliteUnavailable(f"lib{name} is not installed ({INSTALL})")
    try:
        return ctypes.CDLL(found)
    except OSError as exc:
        raise FliteUnavailable(f"cannot load {found}: {exc}") from exc


class _Engine:
    def __init__(self) -> None:
        lib = _load("flite")
        lib.flite_init.restype = ctypes.c_int
        lib.flite_synth_text.restype = _P
        lib.flite_synth_text.argtypes = [ctypes.c_char_p, _P]
        lib.utt_relation.restype = _P
        lib.utt_relation.argtypes = [_P, ctypes.c_char_p]
        lib.relation_head.restype = _P
        lib.relation_head.argtypes = [_P]
        lib.item_next.restype = _P
        lib.item_next.argtypes = [_P]
        lib.item_feat_string.restype = ctypes.c_char_p
        lib.item_feat_string.argtypes = [_P, ctypes.c_char_p]
        lib.item_feat_float.restype = ctypes.c_float
        lib.item_feat_float.argtypes = [_P, ctypes.c_char_p]
        lib.ffeature_string.restype = ctypes.c_char_p
        lib.ffeature_string.argtypes = [_P, ctypes.c_char_p]
        lib.ffeature_float.restype = ctypes.c_float
        lib.ffeature_float.argtypes = [_P, ctypes.c_char_p]
        lib.utt_wave.restype = ctypes.POINTER(_Wave)
        lib.utt_wave.argtypes = [_P]
        lib.delete_utterance.argtypes = [_P]
        lib.flite_init()
        self.libc = ctypes.CDLL(None)  # the C library's srand, shared with libflite
        self.libc.srand.argtypes = [ctypes.c_uint]
        self.lib = lib
        self.voices: dict[str, int] = {}
        self._keep: list[ctypes.CDLL] = []

    def voice(self, name: str) -> int:
        if name not in self.voices:
            if not name.isidentifier():
                raise FliteUnavailable(f"not a flite voice name: {name!r}")
            vlib = _load(f"flite_cmu_us_{name}")
            register = getattr(vlib, f"register_cmu_us_{name}")
            register.restype = _P
            register.argtypes = [ctypes.c_char_p]
            voice = register(None)
            if not voice:
                raise FliteUnavailable(f"flite voice {name!r} did not register")
            self._keep.append(vlib)
            self.voices[name] = voice
        return self.voices[name]

    def items(self, utt: int, relation: bytes):
        rel = self.lib.utt_relation(utt, relation)
        item = self.lib.relation_head(rel) if rel else None
        while item:
            yield item
            item = self.lib.item_next(item)

    def synth(self, text: str, voice: str) -> RawUtterance:
        lib = self.lib
        self.libc.srand(zlib.crc32(f"{voice}\n{text}".encode()))
        utt = lib.flite_synth_text(text.encode("utf-8"), self.voice(voice))
        if not utt:
            raise FliteUnavailable(f"flite failed to speak {text!r} with voice {voice!r}")
        try:
            wave = lib.utt_wave(utt)
            if not wave:
                raise FliteUnavailable(f"flite made no wave for {text!r} with voice {voice!r}")
            w = wave.contents
            count = w.num_samples * w.num_channels
            pcm = np.ctypeslib.as_array(w.samples, shape=(count,)) if count else np.zeros(0)
            if w.num_channels > 1:
                pcm = pcm.reshape(-1, w.num_channels)[:, 0]
            samples = (pcm.astype(np.float32) / 32768.0).copy()
            rate = int(w.sample_rate)
            segments = [
                (lib.item_feat_string(s, b"name").decode(), float(lib.item_feat_float(s, b"end")))
                for s in self.items(utt, b"Segment")
            ]
            words = [
                (
                    (lib.ffeature_string(word, b"R:Token.parent.name") or b"?").decode(
                        "utf-8", "replace"
                    ),
                    float(
                        lib.ffeature_float(
                            word, b"R:SylStructure.daughter1.daughter1.R:Segment.p.end"
                        )
                    ),
                )
                for word in self.items(utt, b"Word")
            ]
        finally:
            lib.delete_utterance(utt)
        return RawUtterance(text, samples, rate, segments, words)


_lock = threading.Lock()
_engine: _Engine | None = None


def _get() -> _Engine:
    global _engine
    if _engine is None:
        _engine = _Engine()
    return _engine


def available(voice: str | None = None) -> bool:
    """Whether libflite (and ``voice``'s library) is installed."""
    if ctypes.util.find_library("flite") is None:
        return False
    return voice is None or ctypes.util.find_library(f"flite_cmu_us_{voice}") is not None


def phoneset() -> tuple[str, list[str], str]:
    """The ``us`` phoneset as libflite_usenglish holds it: (name, phones, silence)."""
    lib = _load("flite_usenglish")
    ps = _Phoneset.in_dll(lib, "us_phoneset")
    names = [ps.phonenames[i].decode() for i in range(ps.num_phones)]
    return ps.name.decode(), names, ps.silence.decode()


def synthesize_raw(texts: list[str], voice: str) -> list[RawUtterance]:
    """Speak each of ``texts`` with Flite's ``voice``: what Flite reports, before mapping."""
    with _lock:
        engine = _get()
        return [engine.synth(text, voice) for text in texts]


def flite_to_arpabet(name: str) -> str:
    """ARPAbet for a Flite us-phoneset phone; ``KeyError`` for an unknown one."""
    return FLITE_TO_ARPABET[name]


def to_utterance(raw: RawUtterance) -> Utterance:
    """The ``Utterance`` of ``raw``: segments from each end time to the next, cut to
    the sound, each carrying its ARPAbet (``ValueError`` listing unmapped phones)."""
    unmapped = sorted({n for n, _ in raw.segments if n not in FLITE_TO_ARPABET})
    if unmapped:
        raise ValueError(f"Flite phones with no ARPAbet mapping: {unmapped}")
    return _segments_to_utterance(raw)


def synthesize_many(texts: list[str], voice: str = "kal16") -> list[Utterance]:
    """Speak ``texts`` with Flite's ``voice``; see ``synthesize``."""
    return [to_utterance(r) for r in synthesize_raw(list(texts), voice)]


def synthesize(text: str, *, voice: str = "kal16") -> Utterance:
    """Speak ``text`` with Flite and return the audio with its phone timings.

    Parameters
    ----------
    text : str
        What to say (plain text).
    voice : str
        A Flite voice: ``kal16``, ``awb``, ``rms``, ``slt`` (or ``kal``, 8 kHz).

    Returns
    -------
    Utterance
        Mono float32 samples at the voice's rate (16 kHz; 8 kHz for ``kal``) and
        the segments (Flite's phone names, ``arpabet`` set; ``pau`` silences).
    """
    return synthesize_many([text], voice)[0]
