"""Speech with exactly known phoneme timings, synthesised by libespeak-ng.

libespeak-ng reports a phoneme event, with its position in the audio, for each
phoneme it speaks.  This module reads those events through ``ctypes`` (no
headers, no compiled code) and returns the audio with its phoneme segments, the
ground truth the recognizers are scored against.

libespeak-ng keeps global state, so calls are serialised with a lock; run
synthesis in separate processes to use several cores.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import threading
from dataclasses import dataclass

import numpy as np

from soundsync_tui.recognizers.shapes import SILENCE

# speak_lib.h
_AUDIO_OUTPUT_SYNCHRONOUS = 2
_INITIALIZE_PHONEME_EVENTS = 0x0001
_INITIALIZE_DONT_EXIT = 0x8000
_EVENT_LIST_TERMINATED = 0
_EVENT_WORD = 1
_EVENT_END = 5
_EVENT_MSG_TERMINATED = 6
_EVENT_PHONEME = 7
_POS_CHARACTER = 1
_CHARS_UTF8 = 1
_PARAM_RATE = 1
_PARAM_PITCH = 3


class _Id(ctypes.Union):
    _fields_ = [("number", ctypes.c_int), ("name", ctypes.c_char_p), ("string", ctypes.c_char * 8)]


class _Event(ctypes.Structure):
    _fields_ = [
        ("type", ctypes.c_int),
        ("unique_identifier", ctypes.c_uint),
        ("text_position", ctypes.c_int),
        ("length", ctypes.c_int),
        ("audio_position", ctypes.c_int),
        ("sample", ctypes.c_int),
        ("user_data", ctypes.c_void_p),
        ("id", _Id),
    ]


_CALLBACK = ctypes.CFUNCTYPE(
    ctypes.c_int, ctypes.POINTER(ctypes.c_short), ctypes.c_int, ctypes.POINTER(_Event)
)


class EspeakUnavailable(RuntimeError):
    """libespeak-ng could not be loaded or initialised."""


@dataclass(frozen=True)
class PhonemeSegment:
    """One phoneme from ``start`` to ``end`` seconds: ``name`` as the synthesiser
    calls it (an espeak-ng mnemonic, ``_`` for a pause), ``arpabet`` its ARPAbet
    when the synthesiser is not espeak-ng (Festival), else ``None``."""

    name: str
    start: float
    end: float
    arpabet: str | None = None


@dataclass(frozen=True)
class Utterance:
    """Synthesised speech and its ground truth."""

    text: str
    samples: np.ndarray  # float32 mono in [-1, 1]
    rate: int
    phonemes: list[PhonemeSegment]
    words: list[tuple[str, float]]  # (word as written, start seconds)

    @property
    def duration(self) -> float:
        return len(self.samples) / self.rate


class _Engine:
    def __init__(self) -> None:
        name = ctypes.util.find_library("espeak-ng") or "libespeak-ng.so.1"
        try:
            lib = ctypes.CDLL(name)
        except OSError as exc:
            raise EspeakUnavailable(f"cannot load libespeak-ng ({name}): {exc}") from exc
        lib.espeak_Initialize.restype = ctypes.c_int
        lib.espeak_Initialize.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_char_p, ctypes.c_int]
        lib.espeak_SetSynthCallback.argtypes = [_CALLBACK]
        lib.espeak_SetVoiceByName.argtypes = [ctypes.c_char_p]
        lib.espeak_SetParameter.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_int]
        lib.espeak_Synth.argtypes = [
            ctypes.c_void_p,
            ctypes.c_size_t,
            ctypes.c_uint,
            ctypes.c_int,
            ctypes.c_uint,
            ctypes.c_uint,
            ctypes.c_void_p,
            ctypes.c_void_p,
        ]
        rate = lib.espeak_Initialize(
            _AUDIO_OUTPUT_SYNCHRONOUS, 0, None, _INITIALIZE_PHONEME_EVENTS | _INITIALIZE_DONT_EXIT
        )
        if rate <= 0:
            raise EspeakUnavailable("espeak_Initialize failed")
        self.lib = lib
        self.rate = rate
        self._chunks: list[np.ndarray] = []
        self._events: list[tuple[int, int, int, str]] = []
        self._callback = _CALLBACK(self._on_synth)  # keep a reference
        lib.espeak_SetSynthCallback(self._callback)

    def _on_synth(self, wav, numsamples, events) -> int:
        if numsamples > 0 and wav:
            self._chunks.append(np.ctypeslib.as_array(wav, shape=(numsamples,)).copy())
        i = 0
        while events[i].type != _EVENT_LIST_TERMINATED:
            ev = events[i]
            if ev.type == _EVENT_PHONEME:
                name = ev.id.string.decode("utf-8", "replace")
                self._events.append((ev.type, ev.audio_position, ev.text_position, name))
            elif ev.type == _EVENT_WORD:
                self._events.append((ev.type, ev.audio_position, ev.text_position, str(ev.length)))
            i += 1
        return 0

    def synth(self, text: str, voice: str, rate_wpm: int, pitch: int) -> Utterance:
        self._chunks, self._events = [], []
        self.lib.espeak_SetVoiceByName(voice.encode())
        self.lib.espeak_SetParameter(_PARAM_RATE, rate_wpm, 0)
        self.lib.espeak_SetParameter(_PARAM_PITCH, pitch, 0)
        data = text.encode("utf-8") + b"\0"
        self.lib.espeak_Synth(data, len(data), 0, _POS_CHARACTER, 0, _CHARS_UTF8, None, None)
        pcm = np.concatenate(self._chunks) if self._chunks else np.zeros(0, np.int16)
        samples = (pcm.astype(np.float32) / 32768.0).copy()
        return _utterance(text, samples, self.rate, self._events)


def _utterance(text, samples, rate, events) -> Utterance:
    duration = len(samples) / rate
    phones = [(pos / 1000.0, name) for kind, pos, _, name in events if kind == _EVENT_PHONEME]
    segments = []
    for i, (start, name) in enumerate(phones):
        end = phones[i + 1][0] if i + 1 < len(phones) else duration
        start, end = min(start, duration), min(end, duration)
        if end > start:
            segments.append(PhonemeSegment(name, start, end))
    words = []
    encoded = text.encode("utf-8")
    for kind, pos, text_pos, length in events:
        if kind == _EVENT_WORD:
            # text_position counts characters from 1
            begin = max(0, text_pos - 1)
            word = text[begin : begin + int(length)] if len(encoded) == len(text) else "?"
            if word.strip():  # espeak-ng sometimes reports an empty word at a pause
                words.append((word, pos / 1000.0))
    return Utterance(text, samples, rate, segments, words)


_lock = threading.Lock()
_engine: _Engine | None = None


def synthesize(
    text: str, *, voice: str = "en-us", rate_wpm: int = 160, pitch: int = 50
) -> Utterance:
    """Speak ``text`` with espeak-ng and return the audio with its phoneme timings.

    Parameters
    ----------
    text : str
        What to say (plain text).
    voice : str
        An espeak-ng voice name, e.g. ``"en-us"`` or ``"en-us+f3"``.
    rate_wpm : int
        Speaking rate in words per minute.
    pitch : int
        Base pitch, 0-100.

    Returns
    -------
    Utterance
        Mono float32 samples at espeak-ng's rate (22050 Hz) and the phoneme
        segments, ``_`` segments being pauses.
    """
    global _engine
    with _lock:
        if _engine is None:
            _engine = _Engine()
        return _engine.synth(text, voice, rate_wpm, pitch)


# espeak-ng's English phoneme mnemonics -> ARPAbet (used to build ground truth).
ESPEAK_TO_ARPABET: dict[str, str] = {
    "a": "AE", "a#": "AH", "A:": "AA", "A@": "AA", "0": "AA", "aa": "AE", "a2": "AH",
    "aI": "AY", "aI@": "AY", "aI3": "AY", "aU": "AW", "aU@": "AW",
    "@": "AH", "@-": "AH", "@2": "AH", "@5": "AH", "@L": "L", "@r": "ER",
    "3": "ER", "3:": "ER", "e@": "EH", "E": "EH", "E2": "EH", "E@": "EH", "eI": "EY",
    "i": "IY", "i:": "IY", "i@": "IY", "i@3": "IY", "I": "IH", "I#": "IH", "I2": "IH",
    "O:": "AO", "O@": "AO", "O": "AO", "O2": "AO", "OI": "OY", "o@": "AO", "oU": "OW",
    "oU#": "OW", "U": "UH", "U@": "UH", "u:": "UW", "V": "AH",
    "p": "P", "b": "B", "t": "T", "d": "D", "k": "K", "g": "G", "m": "M", "n": "N",
    "N": "NG", "f": "F", "v": "V", "T": "TH", "D": "DH", "s": "S", "z": "Z", "S": "SH",
    "Z": "ZH", "h": "HH", "tS": "CH", "dZ": "JH", "l": "L", "r": "R", "w": "W", "j": "Y",
    "?": "T", "t#": "T", "d#": "D", "n-": "N", "m-": "M", "l/": "L", "r-": "R", "x": "HH",
    "W": "W", "z#": "Z", "s#": "S",
}  # fmt: skip


def segment_arpabet(segment: PhonemeSegment) -> str:
    """The ARPAbet of a segment from any synthesiser (``SIL`` for pauses)."""
    if segment.arpabet is not None:
        return segment.arpabet
    return espeak_to_arpabet(segment.name)


def espeak_to_arpabet(name: str) -> str:
    """ARPAbet for an espeak-ng English phoneme (``SIL`` for pauses ``_``, ``_:`` ...)."""
    name = name.strip()
    if not name or name.startswith("_"):
        return SILENCE
    if name in ESPEAK_TO_ARPABET:
        return ESPEAK_TO_ARPABET[name]
    for cut in range(len(name) - 1, 0, -1):  # "oU;" -> "oU"
        if name[:cut] in ESPEAK_TO_ARPABET:
            return ESPEAK_TO_ARPABET[name[:cut]]
    return "T"  # an unknown consonant-like sound; B in Rhubarb's set
