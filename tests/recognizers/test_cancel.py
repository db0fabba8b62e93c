"""Cancelling a PocketSphinx decode midway, whatever the sound's length."""

import threading

import numpy as np
import pytest

from soundsync_dev.evaluation.corpus import HARVARD, spoken
from soundsync_tui.recognizers import forced_alignment, sphinx
from soundsync_tui.recognizers.base import Cancelled
from soundsync_tui.recognizers.dialog import ALIGN_OPTIONS, dictionary_words
from soundsync_tui.recognizers.registry import Registry
from soundsync_tui.recognizers.text import words_of


@pytest.fixture(scope="module")
def long_line():
    """About 30 s of continuous speech (the recognizers cut it at pauses into pieces
    of up to 20 s; the decoder tests give it to PocketSphinx whole)."""
    u = spoken(" ".join(HARVARD[:10]))
    assert 25 < u.duration < 40
    return u


class Canceller:
    """A cancel flag set by another thread once the decode has reported ``after``
    times: the decoding thread waits (at that report) until the other thread has
    set the flag, so what follows does not depend on timing."""

    def __init__(self, after: int):
        self.after, self.reports = after, []
        self.flag = threading.Event()
        self._asked = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        self._asked.wait(30)
        self.flag.set()

    def report(self, fraction):
        self.reports.append(fraction)
        if len(self.reports) == self.after:
            self._asked.set()
            assert self.flag.wait(30), "the cancelling thread did not run"

    def tick(self, fraction):  # for sphinx's functions: raise when cancelled
        if self.flag.is_set():
            raise Cancelled("recognition cancelled")
        self.report(fraction)


def test_a_30_second_decode_stops_at_the_next_half_second_step(long_line):
    pcm = sphinx.prepare(long_line.samples, long_line.rate)
    steps = -(-len(pcm) // sphinx.STEP)
    assert steps >= 50  # fed in half-second steps, not whole
    c = Canceller(after=3)
    with pytest.raises(Cancelled):
        sphinx.recognise_phones(pcm, c.tick)
    assert len(c.reports) == 3  # no step was decoded after the flag was seen
    assert c.reports[-1] == pytest.approx(3 * sphinx.STEP / len(pcm))


def test_forced_alignment_stops_too_and_the_decoders_stay_usable(long_line):
    pcm = sphinx.prepare(long_line.samples, long_line.rate)
    known, _ = dictionary_words(words_of(long_line.text))
    words = [spoken for _, spoken in known]
    # 30 seconds of words cannot be aligned to the first two: both passes say so
    assert sphinx.word_times(pcm[: 2 * sphinx.RATE], words, **ALIGN_OPTIONS) == []
    assert forced_alignment.align_words(pcm[: 2 * sphinx.RATE], words, **ALIGN_OPTIONS) == []
    c = Canceller(after=2)
    with pytest.raises(Cancelled):
        sphinx.word_times(pcm, words, c.tick, **ALIGN_OPTIONS)
    assert len(c.reports) == 2
    steps = -(-len(pcm) // sphinx.STEP)
    c = Canceller(after=steps // 2)  # halfway through align_words' word pass
    with pytest.raises(Cancelled):
        forced_alignment.align_words(pcm, words, c.tick, **ALIGN_OPTIONS)
    assert len(c.reports) == steps // 2 and 0.4 < c.reports[-1] < 0.6
    short = sphinx.prepare(long_line.samples[: 3 * long_line.rate], long_line.rate)
    first = sphinx.recognise_phones(short)
    c = Canceller(after=1)
    with pytest.raises(Cancelled):
        sphinx.recognise_phones(pcm, c.tick)
    assert sphinx.recognise_phones(short) == first  # no state left behind


@pytest.mark.parametrize("name, after", [("phoneme", 3), ("dialog", 4)])
def test_the_recognizers_stop_midway_through_a_long_line(long_line, name, after):
    c = Canceller(after=after)
    rec = Registry().load(name)
    with pytest.raises(Cancelled):
        rec.recognize(
            long_line.samples,
            long_line.rate,
            24,
            progress=c.report,
            cancel=c.flag.is_set,
            text=long_line.text,
        )
    # stopped at the first report after the cancel, early in the work (phoneme
    # reports every 2 s of sound scored, dialog every half second decoded)
    assert len(c.reports) == after and c.reports[-1] < 0.15


def test_the_result_does_not_depend_on_the_step(long_line, monkeypatch):
    """Normalisation is over the whole sound, not what has been fed so far: the
    same phones whatever the step size (where cancel can happen)."""
    x = long_line.samples[: 8 * long_line.rate]
    pcm = sphinx.prepare(x, long_line.rate)
    half = sphinx.recognise_phones(pcm)
    monkeypatch.setattr(sphinx, "STEP", 4 * sphinx.STEP)
    assert sphinx.recognise_phones(pcm) == half
    # and not on the sound before it: a quieter copy (a different cepstral mean)
    # decoded in between changes nothing
    sphinx.recognise_phones(sphinx.prepare(0.1 * x, long_line.rate))
    assert sphinx.recognise_phones(pcm) == half


def test_digital_silence_is_given_faint_noise():
    pcm = np.frombuffer(sphinx.prepare(np.zeros(16000, np.float32), 16000), "<i2")
    frames = pcm[: len(pcm) // 160 * 160].reshape(-1, 160)
    assert (np.abs(frames).max(axis=1) > 0).all()
    assert pcm.std() < 5  # a few 16-bit steps: -80 dB below full scale
