"""A run over part of a sound judges loudness against the whole sound's loudest frame.

The sound: a loud burst, a pause, then a quiet part whose own loudest frame is far
below the burst.  Run over the quiet part only, ``volume`` must give there what a run
over the whole sound gives (the old behaviour measured the part against itself and
called its loudest frames "extreme").
"""

from __future__ import annotations

import numpy as np
import pytest
import soundfile as sf

from soundsync_tui.model import History, Link, SetRecognizerConfig, parse_keyset, parse_track
from soundsync_tui.model.timing import frame_to_sample
from soundsync_tui.recognizers.apply import (
    peak_frame_rms,
    recognize_range,
    reference_level,
    run_on_sound_file,
)
from soundsync_tui.recognizers.base import Cancelled, Recognizer, RecognizerError, Result
from soundsync_tui.recognizers.registry import Registry, run_isolated
from soundsync_tui.recognizers.signal import frame_rms
from soundsync_tui.recognizers.speech import loudness_db

RATE = 16000
FPS = 24
# frames 0..11 loud, 12..17 silent, 18..53 quiet (alternating 0.03 and 0.12), 54..59 silent
AMPS = [0.9] * 12 + [0.0] * 6 + ([0.03] * 6 + [0.12] * 6) * 3 + [0.0] * 6
QUIET = (18, 53)
LINKS = [
    Link("closed", "head", "closed"),
    Link("half", "head", "open"),
    Link("extreme", "head", "wide"),
]
KEY = {"closed": "closed", "half": "open", "extreme": "wide"}
KEYSET = """begin keyset head
    key open 0
    key closed 10
    key wide 20
end
"""


def tone(amps, rate=RATE, fps=FPS):
    """A 200 Hz tone whose amplitude is set frame by frame (frame edges as the model's)."""
    n = frame_to_sample(len(amps), fps, rate)
    t = np.arange(n) / rate
    amp = np.zeros(n)
    for f, a in enumerate(amps):
        amp[frame_to_sample(f, fps, rate) : frame_to_sample(f + 1, fps, rate)] = a
    return (amp * np.sin(2 * np.pi * 200 * t)).astype(np.float32)


def poses(matches, first, last, offset=0):
    """The target held at each frame ``first..last`` (matches at frame + offset)."""
    ms = sorted(matches, key=lambda m: m.frame)
    out, cur, j = [], None, 0
    for f in range(first, last + 1):
        while j < len(ms) and ms[j].frame + offset <= f:
            cur = ms[j].target
            j += 1
        out.append(cur)
    return out


def track_poses(track, first, last):
    evs = track.keytrack("head").events
    out = []
    for f in range(first, last + 1):
        held = [e.key for e in evs if e.frame <= f]
        out.append(held[-1] if held else None)
    return out


def piece(x, start, end, rate=RATE):
    return x[frame_to_sample(start, FPS, rate) : frame_to_sample(end + 1, FPS, rate)]


@pytest.fixture(scope="module")
def volume():
    return Registry().load("volume")


def test_quiet_part_alone_gives_what_the_whole_sound_gives_there(volume):
    x = tone(AMPS)
    a, b = QUIET
    whole = poses(volume.recognize(x, RATE, FPS), a, b)
    # the whole sound's view of the quiet part: closed and half, never extreme
    assert set(whole) == {"closed", "half"}
    ref = reference_level(x, RATE, FPS)
    part = poses(volume.recognize(piece(x, a, b), RATE, FPS, reference=ref), a, b, offset=a)
    assert part == whole
    # the old behaviour (the part against its own loudest frame) differs
    old = poses(volume.recognize(piece(x, a, b), RATE, FPS), a, b, offset=a)
    assert "extreme" in old and old != whole


def test_event_values_follow_the_whole_sound_too(volume):
    x = tone(AMPS)
    a, b = QUIET
    whole = {m.frame: (m.target, m.strength) for m in volume.recognize(x, RATE, FPS)}
    ref = reference_level(x, RATE, FPS)
    part = volume.recognize(piece(x, a, b), RATE, FPS, reference=ref)
    opened = [m for m in part if m.target == "half"]
    assert opened
    for m in opened:
        assert whole[m.frame + a] == (m.target, pytest.approx(m.strength, abs=1e-3))


def test_loudness_db_reference_is_optional_and_the_louder_wins():
    x = tone([0.1] * 4 + [0.05] * 4)
    own = loudness_db(x, RATE, FPS)
    assert max(own) == 0.0 and own[:4] == pytest.approx(
        0.0, abs=0.2
    )  # today's behaviour: own peak is 0 dB
    np.testing.assert_allclose(loudness_db(x, RATE, FPS, None), own)
    against = loudness_db(x, RATE, FPS, reference=1.0 / np.sqrt(2))  # a full-scale sine
    assert against[:4] == pytest.approx(-20.0, abs=0.2)
    assert against[4:] == pytest.approx(-26.0, abs=0.2)
    # a reference below the samples' own loudest frame cannot push them above 0 dB
    np.testing.assert_allclose(loudness_db(x, RATE, FPS, reference=0.001), own)
    assert list(loudness_db(np.zeros(RATE), RATE, FPS, reference=0.0)[:2]) == [-120.0, -120.0]


@pytest.mark.parametrize("rate", [16000, 44100])
def test_peak_frame_rms_in_blocks_is_the_loudest_frame(rate):
    rng = np.random.default_rng(3)
    x = rng.normal(0, 0.1, (rate * 2 + 123, 2)) * np.linspace(0, 1, rate * 2 + 123)[:, None]
    x = x.astype(np.float32)
    expected = float(frame_rms(x.mean(axis=1), rate, FPS).max())
    for block in (997, 5000, 1 << 20):
        got = peak_frame_rms(lambda a, b: x[a:b], len(x), rate, FPS, block=block)
        assert got == pytest.approx(expected, rel=1e-5)
    assert peak_frame_rms(lambda a, b: x[a:b], 0, rate, FPS) == 0.0
    with pytest.raises(Cancelled):
        peak_frame_rms(lambda a, b: x[a:b], len(x), rate, FPS, lambda: True)


def test_recognize_range_uses_the_whole_sound(volume):
    x = tone(AMPS)
    a, b = QUIET
    keyset = parse_keyset(KEYSET, "m.keyset")
    SetRecognizerConfig(keyset, "volume", {}, LINKS).apply()
    whole_track = parse_track("fps 24\n")
    recognize_range(whole_track, keyset, volume, x, RATE, 0, len(AMPS) - 1)
    part_track = parse_track("fps 24\n")
    history = History()
    recognize_range(part_track, keyset, volume, x, RATE, a, b, history=history)
    expected = track_poses(whole_track, a, b)
    assert set(expected) == {"closed", "open"}
    assert track_poses(part_track, a, b) == expected
    old = poses(volume.recognize(piece(x, a, b), RATE, FPS), a, b, offset=a)
    assert [KEY[t] for t in old] != expected


def write_sound(path, x, rate, channels=2):
    data = np.stack([x] * channels, axis=1) if channels > 1 else x
    sf.write(path, data, rate, subtype="PCM_16")


@pytest.mark.parametrize("rate", [16000, 44100])
def test_the_editor_path_reads_the_part_and_measures_the_whole(tmp_path, volume, rate):
    """``run_on_sound_file`` is what the recognizer screen's worker runs."""
    x = tone(AMPS, rate)
    path = tmp_path / "loud-then-quiet.wav"
    write_sound(path, x, rate)
    a, b = QUIET
    whole = run_on_sound_file(volume, path, 0, len(AMPS) - 1, FPS)
    expected = poses(whole.matches, a, b)
    assert set(expected) == {"closed", "half"}
    part = run_on_sound_file(volume, path, a, b, FPS)
    assert poses(part.matches, a, b, offset=a) == expected
    data, _ = sf.read(path, dtype="float32", always_2d=True)
    old = volume.analyse(piece(data, a, b, rate), rate, FPS)
    assert poses(old.matches, a, b, offset=a) != expected
    with pytest.raises(Cancelled):
        run_on_sound_file(volume, path, a, b, FPS, cancel=lambda: True)


def test_the_screen_worker_runs_through_run_on_sound_file(tmp_path, volume):
    """The screen's ``_work`` gives what ``run_on_sound_file`` gives (called on an
    unmounted screen: it needs only its registry)."""
    from soundsync_tui.screens.recognize import RecognizeScreen

    x = tone(AMPS)
    path = tmp_path / "s.wav"
    write_sound(path, x, RATE)
    a, b = QUIET
    screen = RecognizeScreen.__new__(RecognizeScreen)  # no app: only _work is used
    screen.registry = Registry()
    screen.fraction = 0.0

    class Flag:
        def is_set(self):
            return False

    got = screen._work("volume", {}, {}, LINKS, a, b, None, path, FPS, Flag())
    assert got == run_on_sound_file(volume, path, a, b, FPS)
    assert screen.fraction == 1.0
    assert "extreme" not in {m.target for m in got.matches}


class OldAnalyse(Recognizer):
    """A plug-in from before ``reference``: it overrides analyse without it."""

    name = "old"

    def analyse(self, samples, rate, fps, settings=None, progress=None, cancel=None, *, text=None):
        return Result([])


class Ignores(Recognizer):
    """A plug-in that implements run and never looks at job.reference."""

    name = "ignores"

    def run(self, mono, rate, fps, settings, job, *, text=None):
        return Result([])


def test_plugins_that_ignore_the_reference_still_run(volume):
    spec = volume.spec
    x = tone(AMPS)
    for cls in (OldAnalyse, Ignores):
        rec = cls(spec)
        assert run_isolated(rec, x, RATE, FPS, reference=0.5) == Result([])
        assert rec.recognize(x, RATE, FPS, {}, None, None) == []


@pytest.mark.parametrize("bad", [-1.0, float("nan"), float("inf"), "loud"])
def test_a_bad_reference_is_refused(volume, bad):
    with pytest.raises(RecognizerError, match="reference"):
        volume.analyse(tone(AMPS), RATE, FPS, reference=bad)
