"""Run by test_audio_player_real.py in a subprocess whose HOME holds a capture
.asoundrc: plays known signals through the real player and writes what it saw
(positions, scrub timings) as JSON to argv[1]."""

from __future__ import annotations

import json
import sys
import time

import numpy as np

from soundsync_tui.audio.player import make_player


def signal(frames, channels, seed):
    rng = np.random.default_rng(seed)
    return (rng.integers(-20000, 20000, size=(frames, channels)) / 32768.0).astype(np.float32)


def wait(player, limit=3.0):
    t = time.perf_counter()
    while player.playing and time.perf_counter() - t < limit:
        time.sleep(0.002)
    time.sleep(0.04)  # a gap of silence between scenarios


def main(out_path, device=None):
    report = {}
    p = make_player(device)
    report["available"], report["reason"] = p.available, p.reason
    if not p.available:
        json.dump(report, open(out_path, "w"))
        return
    x = signal(24000, 2, 1)
    p.load(x, 48000)
    time.sleep(0.03)
    p.play(1000, 5800)
    wait(p)
    p.play(1000, 5800, reverse=True)
    wait(p)
    p.play(0, 12000, speed=1.25)
    wait(p)
    # looping: let it go round a few times, following the playhead
    p.play(2000, 2960, loop=True)
    positions = []
    t = time.perf_counter()
    while time.perf_counter() - t < 0.12:
        positions.append(p.position)
        time.sleep(0.003)
    report["loop_positions"] = positions
    report["loop_playing"] = p.playing
    p.stop()
    report["after_stop_playing"] = p.playing
    time.sleep(0.06)
    p.scrub(3, 30)
    v = p.last_voice
    wait(p)
    report["scrub_latency_s"] = v.first_output - v.requested
    report["blocksize"] = p.blocksize
    # rapid steps: ten scrubs a millisecond apart must not queue up
    t = time.perf_counter()
    for f in range(4, 14):
        p.scrub(f, 30)
        time.sleep(0.001)
    report["rapid_seconds"] = time.perf_counter() - t
    wait(p)
    # a long play, sampling the playhead
    p.play(0, 24000)
    positions = []
    t0 = time.perf_counter()
    while p.playing:
        positions.append((time.perf_counter() - t0, p.position))
        time.sleep(0.01)
    report["play_positions"] = positions
    wait(p)
    time.sleep(0.3)  # let the device's buffers drain into the capture before closing
    report["callback_errors"] = p.callback_errors
    # a mono sound at another rate opens a second stream (a second capture)
    # as int16 (the player keeps it so, at half the memory)
    p.load((signal(11025, 1, 2)[:, 0] * 32768).astype(np.int16), 22050)
    time.sleep(0.03)
    p.play(500, 3000)
    wait(p)
    p.scrub(2, 24)
    wait(p)
    time.sleep(0.3)
    p.close()
    json.dump(report, open(out_path, "w"))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else None)
