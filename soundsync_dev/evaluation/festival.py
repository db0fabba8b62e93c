"""Speech with exactly known phone timings, synthesised by Festival.

A second synthesis family beside espeak-ng (``espeak.py``): Festival's voices
``kal_diphone`` and ``ked_diphone`` (diphone concatenation, Debian packages
``festvox-kallpc16k`` and ``festvox-kdlpc16k``) and ``cmu_us_slt_arctic_hts``
(an HTS statistical voice trained on recordings, ``festvox-us-slt-hts``: the
closest to real speech available here).  ``festival --batch`` runs a Scheme
script that synthesises each sentence, saves its waveform and prints each
segment of the utterance's ``Segment`` relation with its end time, which is the
ground truth.

All three voices use Festival's ``radio`` phoneset (lower-case ARPAbet with a
few extras: ``ax``, ``axr``, ``dx``, ``el``, ``em``, ``en``, ``hv``, ``nx``;
silences ``pau``, ``h#``, ``brth``), checked in each voice's definition
(``(PhoneSet.select 'radio)``).
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
import wave
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from soundsync_tui.recognizers.shapes import SILENCE

from .espeak import PhonemeSegment, Utterance

VOICES = ("kal_diphone", "ked_diphone", "cmu_us_slt_arctic_hts")
INSTALL = "apt-get install festival festvox-kallpc16k festvox-kdlpc16k festvox-us-slt-hts"

# Festival's radio phoneset -> ARPAbet (PocketSphinx's en-us phones).
FESTIVAL_TO_ARPABET: dict[str, str] = {
    "aa": "AA", "ae": "AE", "ah": "AH", "ao": "AO", "aw": "AW", "ax": "AH", "axr": "ER",
    "ay": "AY", "eh": "EH", "er": "ER", "ey": "EY", "ih": "IH", "iy": "IY", "ow": "OW",
    "oy": "OY", "uh": "UH", "uw": "UW",
    "b": "B", "ch": "CH", "d": "D", "dh": "DH", "dx": "D", "el": "L", "em": "M", "en": "N",
    "f": "F", "g": "G", "hh": "HH", "hv": "HH", "jh": "JH", "k": "K", "l": "L", "m": "M",
    "n": "N", "nx": "N", "ng": "NG", "p": "P", "r": "R", "s": "S", "sh": "SH", "t": "T",
    "th": "TH", "v": "V", "w": "W", "y": "Y", "z": "Z", "zh": "ZH",
    "pau": SILENCE, "h#": SILENCE, "brth": SILENCE,
}  # fmt: skip


class FestivalUnavailable(RuntimeError):
    """The ``festival`` program (or a voice) is not installed or failed."""


@dataclass(frozen=True)
class RawUtterance:
    """What Festival reported, before mapping: segment ``(name, end seconds)``."""

    text: str
    samples: np.ndarray
    rate: int
    segments: list[tuple[str, float]]
    words: list[tuple[str, float]]


def available(voice: str | None = None) -> bool:
    """Whether ``festival`` is on the PATH (and ``voice`` is installed)."""
    if shutil.which("festival") is None:
        return False
    if voice is None:
        return True
    return any(Path("/usr/share/festival/voices").glob(f"*/{voice}"))


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


_SCRIPT = """
(define (soundsync::say text wav)
  (set! utt (eval (list (quote Utterance) (quote Text) text)))
  (utt.synth utt)
  (utt.save.wave utt wav 'riff)
  (format t "@@UTT\\n")
  (mapcar (lambda (s) (format t "@@SEG %s %f\\n" (item.name s) (item.feat s "end")))
          (utt.relation.items utt 'Segment))
  (mapcar (lambda (w)
            (format t "@@WORD %s %f\\n" (item.feat w "R:Token.parent.name")
                    (item.feat w "R:SylStructure.daughter1.daughter1.segment_start")))
          (utt.relation.items utt 'Word))
  t)
"""


def synthesize_raw(texts: list[str], voice: str) -> list[RawUtterance]:
    """Speak each of ``texts`` with Festival's ``voice`` in one ``festival`` process."""
    if shutil.which("festival") is None:
        raise FestivalUnavailable(f"festival is not installed ({INSTALL})")
    with tempfile.TemporaryDirectory(prefix="soundsync-festival-") as tmp:
        folder = Path(tmp)
        lines = [f"(voice_{voice})", _SCRIPT]
        wavs = []
        for i, text in enumerate(texts):
            wav = folder / f"{i}.wav"
            wavs.append(wav)
            lines.append(f"(soundsync::say {_quote(text)} {_quote(str(wav))})")
        script = folder / "say.scm"
        script.write_text("\n".join(lines) + "\n", encoding="utf-8")
        done = subprocess.run(
            ["festival", "--batch", str(script)], capture_output=True, text=True, check=False
        )
        blocks = _parse(done.stdout)
        if done.returncode != 0 or len(blocks) != len(texts) or "SIOD ERROR" in done.stderr:
            raise FestivalUnavailable(
                f"festival failed with voice {voice!r} (exit {done.returncode}): "
                + (done.stderr or done.stdout).strip()[-500:]
            )
        out = []
        for text, wav, (segments, words) in zip(texts, wavs, blocks, strict=True):
            samples, rate = _read_wav(wav)
            out.append(RawUtterance(text, samples, rate, segments, words))
        return out


def _parse(stdout: str) -> list[tuple[list[tuple[str, float]], list[tuple[str, float]]]]:
    blocks: list[tuple[list[tuple[str, float]], list[tuple[str, float]]]] = []
    for line in stdout.splitlines():
        if line.startswith("@@UTT"):
            blocks.append(([], []))
        elif line.startswith("@@SEG ") and blocks:
            _, name, end = line.split()
            blocks[-1][0].append((name, float(end)))
        elif line.startswith("@@WORD ") and blocks:
            _, rest = line.split(" ", 1)
            word, start = rest.rsplit(" ", 1)
            blocks[-1][1].append((word, float(start)))
    return blocks


def _read_wav(path: Path) -> tuple[np.ndarray, int]:
    with wave.open(str(path), "rb") as w:
        if w.getsampwidth() != 2:
            raise FestivalUnavailable(f"unexpected sample width {w.getsampwidth()}")
        rate, channels = w.getframerate(), w.getnchannels()
        pcm = np.frombuffer(w.readframes(w.getnframes()), dtype="<i2")
    if channels > 1:
        pcm = pcm.reshape(-1, channels)[:, 0]
    return (pcm.astype(np.float32) / 32768.0).copy(), rate


def festival_to_arpabet(name: str) -> str:
    """ARPAbet for a Festival radio-phoneset phone; ``KeyError`` for an unknown one."""
    return FESTIVAL_TO_ARPABET[name]


def to_utterance(raw: RawUtterance) -> Utterance:
    """The ``Utterance`` of ``raw``: segments from each end time to the next, cut to
    the sound, each carrying its ARPAbet (``ValueError`` listing unmapped phones)."""
    unmapped = sorted({n for n, _ in raw.segments if n not in FESTIVAL_TO_ARPABET})
    if unmapped:
        raise ValueError(f"Festival phones with no ARPAbet mapping: {unmapped}")
    duration = len(raw.samples) / raw.rate
    segments = []
    start = 0.0
    for name, end in raw.segments:
        end = min(end, duration)
        if end > start:
            segments.append(PhonemeSegment(name, start, end, FESTIVAL_TO_ARPABET[name]))
            start = end
    return Utterance(raw.text, raw.samples, raw.rate, segments, list(raw.words))


def synthesize_many(texts: list[str], voice: str = "kal_diphone") -> list[Utterance]:
    """Speak ``texts`` with Festival's ``voice``; see ``synthesize``."""
    return [to_utterance(r) for r in synthesize_raw(list(texts), voice)]


def synthesize(text: str, *, voice: str = "kal_diphone") -> Utterance:
    """Speak ``text`` with Festival and return the audio with its phone timings.

    Parameters
    ----------
    text : str
        What to say (plain text).
    voice : str
        A Festival voice: ``kal_diphone``, ``ked_diphone`` or ``cmu_us_slt_arctic_hts``.

    Returns
    -------
    Utterance
        Mono float32 samples at the voice's rate (16 kHz for the diphone voices)
        and the segments (Festival's phone names, ``arpabet`` set; ``pau`` silences).
    """
    return synthesize_many([text], voice)[0]
