"""The real player through the real PortAudio, into an ALSA ``file`` PCM.

A subprocess (PortAudio reads the ALSA configuration when sounddevice is
imported) plays known signals; the captured stream is correlated with the
source to find each sound, which must then be exactly the expected samples.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from audio_play_scenarios import signal
from scipy.signal import correlate

from soundsync_dev.capture import capture_env, make_capture_home, read_captures
from soundsync_tui.model import timing

HERE = Path(__file__).parent


@pytest.fixture(scope="module")
def played(tmp_path_factory):
    home = make_capture_home(tmp_path_factory.mktemp("alsa-home"))
    out = home / "report.json"
    proc = subprocess.run(
        [sys.executable, str(HERE / "audio_play_scenarios.py"), str(out), "soundsync_capture"],
        env=capture_env(home),
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""  # nothing may reach stderr: the editor draws there
    report = json.loads(out.read_text())
    assert report["available"], report["reason"]
    return report, read_captures(home)


def find(captured, expected, after=0, within=12000):
    """The first offset in ``captured`` (from ``after``, at most ``within`` samples
    later) where ``expected`` correlates as well as anywhere there."""
    end = len(captured) if within is None else after + len(expected) + within
    c = correlate(captured[after:end, 0], expected[:, 0], mode="valid", method="fft")
    return after + int(np.flatnonzero(c >= c.max() * (1 - 1e-4))[0])


X = signal(24000, 2, 1)
FWD = X[1000:5800]
FAST = np.stack(
    [np.interp(np.arange(9600) * 1.25, np.arange(24000), X[:, c]) for c in range(2)], axis=1
).astype(np.float32)
LOOP = X[2000:2960]
S3, E3 = timing.frame_span(3, 30, 48000)
S13, E13 = timing.frame_span(13, 30, 48000)


@pytest.fixture(scope="module")
def located(played):
    """Where each scenario's sound is in the first capture, found in the order played."""
    cap = played[1][0][1]
    at = {"fwd": find(cap, FWD, within=None)}
    at["rev"] = find(cap, FWD[::-1], at["fwd"] + len(FWD))
    at["fast"] = find(cap, FAST, at["rev"] + len(FWD))
    at["loop"] = find(cap, np.tile(LOOP, (3, 1)), at["fast"] + len(FAST))
    at["scrub"] = find(cap, X[S3 + 200 : E3 - 200], at["loop"] + 3 * 960) - 200
    at["rapid"] = find(cap, X[S13 + 200 : E13 - 200], at["scrub"] + 1600) - 200
    at["long"] = find(cap, X, at["rapid"] + 1600)
    return cap, at


def test_two_streams_captured_at_their_rates(played):
    _, caps = played
    assert [(rate, cap.shape[1]) for rate, cap in caps] == [(48000, 2), (22050, 1)]


def test_play_reverse_and_fast_output_exactly_those_samples(played, located):
    report, _ = played
    cap, at = located
    a = at["fwd"]
    np.testing.assert_array_equal(cap[a : a + len(FWD)], FWD)
    assert not np.any(cap[a + len(FWD) : a + len(FWD) + 100])  # once: silence after
    assert not np.any(cap[a - 100 : a])
    a = at["rev"]
    np.testing.assert_array_equal(cap[a : a + len(FWD)], FWD[::-1])
    a = at["fast"]
    np.testing.assert_allclose(cap[a : a + len(FAST)], FAST, atol=1e-6)
    assert report["callback_errors"] == 0


def test_long_play_outputs_the_whole_sound(located):
    cap, at = located
    a = at["long"]
    np.testing.assert_array_equal(cap[a : a + len(X)], X)


def test_loop_repeats_the_range_and_playhead_stays_inside(played, located):
    report, _ = played
    cap, at = located
    a = at["loop"]
    for k in range(4):
        np.testing.assert_array_equal(cap[a + k * 960 : a + (k + 1) * 960], LOOP)
    pos = report["loop_positions"]
    assert report["loop_playing"] and not report["after_stop_playing"]
    assert all(2000 <= p <= 2960 for p in pos)
    assert len(set(pos)) > 5
    assert any(b < a for a, b in zip(pos, pos[1:], strict=False))  # it wrapped


def test_scrub_plays_exactly_the_frame_with_fades(played, located):
    report, _ = played
    cap, at = located
    assert (S3, E3) == (4800, 6400)
    a = at["scrub"]
    np.testing.assert_array_equal(cap[a + 200 : a + 1400], X[S3 + 200 : E3 - 200])
    # sound begins and ends exactly at the frame's edges, faded in and out
    assert not np.any(cap[a - 50 : a])
    assert not np.any(cap[a + 1600 : a + 1700])
    gains = cap[a : a + 96, 0] / X[S3 : S3 + 96, 0]
    assert 0 < gains[0] < 0.05 and 0.95 < gains[-1] <= 1.0
    assert np.all(np.diff(gains) >= -1e-6)  # a rising fade
    tail = cap[a + 1600 - 96 : a + 1600, 0] / X[E3 - 96 : E3, 0]
    assert 0 < tail[-1] < 0.05 and np.all(np.diff(tail) <= 1e-6)
    assert report["scrub_latency_s"] < 1.0


def test_rapid_scrubs_do_not_queue(played, located):
    report, _ = played
    cap, at = located
    a = at["rapid"]
    np.testing.assert_array_equal(cap[a + 200 : a + 1400], X[S13 + 200 : E13 - 200])
    # ten steps were asked for in `rapid_seconds`: what sounded before the last
    # frame lasted about that long (plus a block or two), not nine whole frames
    sounded = np.count_nonzero(cap[at["scrub"] + 1600 : a, 0])
    assert sounded < 9 * 1600 / 2
    assert sounded <= report["rapid_seconds"] * 48000 + 3 * report["blocksize"] + 200


def test_playhead_follows_playback(played):
    report, _ = played
    pos = report["play_positions"]
    assert len(pos) > 10
    samples = [p for _, p in pos]
    assert samples == sorted(samples)
    assert 0 <= samples[0] < 6000 and samples[-1] > 18000
    (t1, p1), (t2, p2) = pos[2], pos[-2]
    assert 0.7 < (p2 - p1) / (t2 - t1) / 48000 < 1.3  # at about the sample rate


def test_mono_stream_plays_and_scrubs(played):
    _, caps = played
    rate, cap = caps[1]
    x = signal(11025, 1, 2)
    a = find(cap, x[500:3000], within=None)
    np.testing.assert_array_equal(cap[a : a + 2500], x[500:3000])
    s, e = timing.frame_span(2, 24, 22050)
    body = x[s + 100 : e - 100]
    b = find(cap, body, a + 2500)
    np.testing.assert_array_equal(cap[b : b + len(body)], body)
