import numpy as np
import pytest

from soundsync_tui.recognizers.registry import Registry
from soundsync_tui.recognizers.volume import levels

RATE = 16000
FPS = 24


def tone(levels_per_frame, rate=RATE, fps=FPS):
    """A 200 Hz tone whose amplitude is set frame by frame."""
    n = int(len(levels_per_frame) * rate / fps)
    t = np.arange(n) / rate
    amp = np.repeat(levels_per_frame, int(np.ceil(n / len(levels_per_frame))))[:n]
    return (amp * np.sin(2 * np.pi * 200 * t)).astype(np.float32)


def frames_of(matches, n):
    out, cur, j = [], None, 0
    ms = sorted(matches, key=lambda m: m.frame)
    for f in range(n):
        while j < len(ms) and ms[j].frame <= f:
            cur = ms[j].target
            j += 1
        out.append(cur)
    return out


def test_volume_follows_loudness():
    amps = [0.0] * 6 + [0.1] * 6 + [0.9] * 6 + [0.0] * 6
    x = tone(amps)
    matches = Registry().load("volume").recognize(x, RATE, FPS)
    got = frames_of(matches, len(amps))
    assert got[1:5] == ["closed"] * 4
    assert got[7:11] == ["half"] * 4
    assert got[13:17] == ["extreme"] * 4
    assert got[19:23] == ["closed"] * 4
    half = next(m for m in matches if m.target == "half")
    extreme = next(m for m in matches if m.target == "extreme")
    assert 0.3 <= half.strength < extreme.strength <= 1.0


def test_stereo_44k_gives_the_same_as_mono_16k():
    amps = [0.0] * 4 + [0.2] * 8 + [0.0] * 4
    mono = Registry().load("volume").recognize(tone(amps), RATE, FPS)
    x = tone(amps, 44100)
    stereo = np.stack([x, x], axis=1)
    assert [
        (m.frame, m.target) for m in Registry().load("volume").recognize(stereo, 44100, FPS)
    ] == [(m.frame, m.target) for m in mono]


def test_hysteresis_and_minimum_hold():
    db = np.array([-30, -19, -21, -19, -21, -30, -30, -30], float)
    # thresholds: half at -20; without hysteresis it flickers
    assert list(levels(db, (-20, -5), 0, 1)) == [0, 1, 0, 1, 0, 0, 0, 0]
    assert list(levels(db, (-20, -5), 3, 1)) == [0, 1, 1, 1, 1, 0, 0, 0]
    db = np.array([-30, -10, -30, -30, -30], float)
    assert list(levels(db, (-20, -5), 0, 3)) == [0, 1, 1, 1, 0]


def test_settings_change_the_result():
    amps = [0.0] * 4 + [0.05] * 6 + [0.0] * 4
    vol = Registry().load("volume")
    assert "half" not in {m.target for m in vol.recognize(tone(amps), RATE, FPS, {"half_db": "-3"})}
    assert "half" in {m.target for m in vol.recognize(tone(amps), RATE, FPS, {"half_db": "-40"})}


def hits(times, rate=RATE, seconds=3.0):
    rng = np.random.default_rng(7)
    x = rng.normal(0, 0.002, int(rate * seconds)).astype(np.float32)
    for t in times:
        i = int(t * rate)
        k = np.arange(1500)
        x[i : i + 1500] += rng.normal(0, 0.6, 1500) * np.exp(-k / 200)
    return x


@pytest.mark.parametrize("rate", [16000, 44100])
def test_onsets_land_on_the_hits(rate):
    times = [0.4, 1.05, 1.5, 2.3]
    matches = Registry().load("onset").recognize(hits(times, rate), rate, FPS)
    stomps = [m.frame for m in matches if m.target == "stomp"]
    assert len(stomps) == len(times)
    for frame, t in zip(stomps, times, strict=True):
        assert abs(frame - t * FPS) <= 1
    lifts = [m.frame for m in matches if m.target == "lift"]
    assert lifts == [f + 6 for f in stomps]


def test_onset_min_gap_and_release_settings():
    times = [0.5, 0.6, 2.0]
    onset = Registry().load("onset")
    matches = onset.recognize(hits(times), RATE, FPS, {"min_gap": "8", "release": "0"})
    assert [m.target for m in matches] == ["stomp", "stomp"]


def test_silence_gives_no_onsets():
    assert Registry().load("onset").recognize(np.zeros(RATE), RATE, FPS) == []


def test_no_release_after_the_end_of_the_sound():
    x = hits([0.4, 2.9])
    matches = Registry().load("onset").recognize(x, RATE, FPS)
    assert [m.target for m in matches] == ["stomp", "lift", "stomp"]
