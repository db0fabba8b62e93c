"""The silent player (the fallback without PortAudio or a device), make_player's
fallbacks, device choice, the voice renderer and the recording fake."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from soundsync_dev.fake_player import FakePlayer
from soundsync_tui.audio import player as player_mod
from soundsync_tui.audio.player import Device, find_device, make_player
from soundsync_tui.audio.silent import SilentPlayer, as_playable
from soundsync_tui.audio.voice import Renderer, make_play_voice, make_scrub_voice


class Clock:
    """A clock moved by hand (seconds; steps that are powers of two, so the
    sample counts are exact)."""

    def __init__(self):
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now

    def advance(self, seconds: float) -> None:
        self.now += seconds


def test_silent_player_keeps_time():
    clock = Clock()
    p = SilentPlayer("no device", clock=clock)
    assert not p.available and p.reason == "no device"
    with pytest.raises(RuntimeError):
        p.play(0, 10)
    p.load(np.zeros(48000, np.float32), 48000)
    p.play(0, 48000)
    assert p.playing and p.position == 0
    clock.advance(1 / 16)
    pos = p.position
    assert pos == 3000  # 1/16 s at 48 kHz
    clock.advance(1 / 64)
    assert p.position == 3750
    p.stop()
    assert not p.playing
    clock.advance(1)
    assert p.position == 3750  # stopped: time no longer moves it
    p.play(0, 48000)
    clock.advance(2)  # past the end of a one-shot play
    assert not p.playing and p.position == 48000


def test_silent_player_runs_on_the_wall_clock_by_default():
    p = SilentPlayer()
    p.load(np.zeros(480_000, np.float32), 48000)  # 10 s: never reached here
    p.play()
    start = time.perf_counter()
    while p.position == 0 and time.perf_counter() - start < 5:
        time.sleep(0.001)
    assert 0 < p.position < 480_000 and p.playing


def test_silent_once_ends_loop_wraps_reverse_runs_backwards():
    clock = Clock()
    p = SilentPlayer(clock=clock)
    p.load(np.zeros((1000, 2), np.float32), 48000)
    p.play(100, 580)  # 480 samples: 10 ms
    clock.advance(1 / 128)  # 375 samples
    assert p.playing and p.position == 475
    clock.advance(1 / 128)
    assert not p.playing and p.position == 580  # ended at its end
    clock.advance(1)
    assert not p.playing and p.position == 580
    p.play(100, 580, loop=True)
    clock.advance(1 / 64)  # 750 samples: once round (480) and 270 more
    assert p.playing and p.position == 370
    clock.advance(1 / 64)  # 1500 = 3 * 480 + 60
    assert p.playing and p.position == 160
    p.play(100, 980, reverse=True, speed=1.25)
    assert p.playing and p.position == 979  # from the last sample
    clock.advance(1 / 128)  # 375 * 1.25 = 468.75 samples back
    assert p.playing and p.position == 510
    clock.advance(1 / 128)  # 937.5 back: past the start (880 samples)
    assert not p.playing and p.position == 100
    p.scrub(2, 100)  # 480 samples a frame at 48 kHz / 100 fps: 960..1000 (the end)
    assert p.playing and p.position == 960
    clock.advance(1 / 2048)  # 23.4375 samples
    assert p.playing and p.position == 983
    clock.advance(1 / 2048)  # 46.875 > 40
    assert not p.playing and p.position == 1000
    p.scrub(50, 100)  # past the end: nothing to play
    assert not p.playing


def test_make_player_falls_back_without_portaudio():
    code = (
        "import ctypes.util\n"
        "ctypes.util.find_library = lambda name: None\n"
        "from soundsync_tui.audio.player import make_player as mp\n"
        "import numpy as np\n"
        "p = mp()\n"
        "print(p.available, p.reason)\n"
        "p.load(np.zeros(100, np.float32), 8000); p.play(); p.scrub(0, 30); p.stop()\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("False PortAudio not found")
    assert "apt-get install libportaudio2" in out.stdout


def test_make_player_without_devices_is_silent(monkeypatch):
    monkeypatch.setattr(player_mod, "list_devices", lambda: [])
    p = make_player()
    assert not p.available and p.reason == "no audio output device"


DEVICES = [
    Device(0, "HDA Intel: ALC (hw:0,0)", "ALSA", 2, 48000.0, False),
    Device(3, "pulse", "ALSA", 32, 44100.0, False),
    Device(5, "default", "ALSA", 32, 44100.0, True),
]


def test_find_device_by_default_index_and_name():
    assert find_device(None, DEVICES).index == 5
    assert find_device("3", DEVICES).name == "pulse"
    assert find_device(0, DEVICES).index == 0
    assert find_device("PULSE", DEVICES).index == 3
    assert "no output device number 9" == find_device("9", DEVICES)
    assert "no output device named 'usb'" in find_device("usb", DEVICES)
    assert "several" in find_device("a", DEVICES)
    assert find_device(None, []) == "no audio output device"
    assert str(DEVICES[2]).startswith("*   5  default")


def test_make_player_with_an_unknown_device_says_so(monkeypatch):
    monkeypatch.setattr(player_mod, "list_devices", lambda: DEVICES)
    monkeypatch.setattr(player_mod, "_import_sounddevice", lambda: (object(), None))
    p = make_player("usb")
    assert not p.available and "no output device named 'usb'" in p.reason


def test_as_playable_shapes():
    a, r = as_playable(np.array([0, 16384, -32768], np.int16), 8000)
    assert a.shape == (3, 1) and a.dtype == np.int16  # kept: half the memory
    a, r = as_playable(np.array([0, 1 << 30, -(1 << 31)], np.int32), 8000)
    assert a.shape == (3, 1) and a.dtype == np.float32 and a[:, 0].tolist() == [0, 0.5, -1]
    a, _ = as_playable(np.full((4, 3), 16384, np.int16), 8000)
    assert a.dtype == np.float32 and a[:, 0].tolist() == [0.5] * 4
    a, _ = as_playable(np.ones((4, 6), np.float32), 8000)
    assert a.shape == (4, 1)
    with pytest.raises(ValueError):
        as_playable(np.zeros(0), 8000)
    with pytest.raises(ValueError):
        as_playable(np.zeros(5), 0)


def test_voice_validation():
    with pytest.raises(ValueError):
        make_play_voice(100, 0, 50, speed=0)
    with pytest.raises(ValueError):
        make_play_voice(100, 60, 50)
    v = make_play_voice(100, -5, 500, reverse=True)
    assert (v.start, v.end, v.step, v.begin) == (0, 100, -1.0, 99.0)
    s = make_scrub_voice(48000, 48000, 3, 30)
    assert (s.start, s.end) == (4800, 6400) and s.envelope.shape == (1600,)
    assert s.envelope[0] < 0.05 and s.envelope[800] == 1 and s.envelope[-1] < 0.05
    assert make_scrub_voice(48000, 48000, 30, 30) is None


def render(renderer, frames, block=256):
    out = np.zeros((frames, renderer.buffer.shape[1]), np.float32)
    for k in range(0, frames, block):
        renderer.render(out[k : k + block])
    return out


def test_int16_buffer_renders_like_float():
    ints = np.random.default_rng(1).integers(-32768, 32768, size=(5000, 2)).astype(np.int16)
    floats = ints.astype(np.float32) / 32768
    for make in (
        lambda: make_play_voice(5000, 10, 4000),
        lambda: make_play_voice(5000, 10, 4000, speed=1.25, reverse=True),
        lambda: make_scrub_voice(5000, 48000, 1, 30),
    ):
        a, b = Renderer(ints, 48000), Renderer(floats, 48000)
        a.pending, b.pending = make(), make()
        np.testing.assert_allclose(render(a, 4500), render(b, 4500), atol=1e-7)


def test_renderer_in_process():
    """The callback's arithmetic without a device (the real tests prove it through PortAudio)."""
    buf = np.arange(1000, dtype=np.float32)[:, None] / 1000
    r = Renderer(buf, 1000)
    r.pending = make_play_voice(1000, 10, 300, loop=True)
    out = render(r, 700)
    np.testing.assert_array_equal(out[:290, 0], buf[10:300, 0])
    np.testing.assert_array_equal(out[290:580, 0], buf[10:300, 0])
    r.pending = make_play_voice(1000, 0, 1000, speed=1.25)
    out = render(r, 900)
    f = r.fade_len  # the looping voice it replaced fades out over the first samples
    np.testing.assert_allclose(out[f:800, 0], np.arange(f, 800) * 1.25 / 1000, atol=1e-6)
    assert np.all(out[:f, 0] > np.arange(f) * 1.25 / 1000)
    assert not np.any(out[800:])
    assert r.pending.done
    # replacing a sounding voice fades it out instead of cutting it
    r.pending = make_play_voice(1000, 500, 1000)
    render(r, 256)
    r.pending = None
    out = render(r, 256)
    gains = np.linspace(1, 0, f + 2)[1:-1]
    np.testing.assert_allclose(out[:f, 0], buf[756 : 756 + f, 0] * gains, rtol=1e-6)
    assert not np.any(out[f:])


def test_fake_player_records_calls():
    p = FakePlayer()
    assert p.available
    p.load(np.zeros((48000, 2), np.float32), 48000)
    p.play(100, 2000, loop=True, speed=1.25)
    p.scrub(3, 30)
    p.stop()
    assert p.names() == ["load", "play", "scrub", "stop"]
    assert p.calls[1] == ("play", 100, 2000, True, 1.25, False)
    assert p.calls[2] == ("scrub", 3, 30.0, 4800, 6400)
    with pytest.raises(ValueError):
        p.play(0, 10, speed=9)
    assert FakePlayer(available=False, reason="audio off").reason == "audio off"


def test_audio_package_imports_neither_textual_nor_sounddevice():
    code = (
        "import sys, soundsync_tui.audio, soundsync_tui.audio.player, soundsync_dev.fake_player\n"
        "print('textual' in sys.modules, 'sounddevice' in sys.modules)\n"
    )
    root = Path(__file__).resolve().parents[2]  # soundsync_dev is imported from the repository
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, cwd=root
    )
    assert out.stdout.split() == ["False", "False"], out.stderr


@pytest.mark.parametrize(
    "voice",
    [
        lambda n, r: make_play_voice(n, 0, n),
        lambda n, r: make_play_voice(n, 100, 30_000, loop=True),
        lambda n, r: make_play_voice(n, 0, n, speed=1.25),
        lambda n, r: make_play_voice(n, 0, n, reverse=True),
        lambda n, r: make_scrub_voice(n, r, 5, 30),
    ],
)
@pytest.mark.parametrize("dtype", ["float32", "int16"])
def test_render_allocates_no_sample_buffers(voice, dtype):
    """The callback's work, traced: no allocation anywhere near a block's size."""
    import tracemalloc

    block = 4096  # 32 KB of stereo float32: an allocated block would stand out
    buf = np.random.default_rng(0).standard_normal((200_000, 2)).astype(np.float32) * 0.3
    if dtype == "int16":
        buf = (buf * 32768).astype(np.int16)
    r = Renderer(buf, 48000)
    out = np.zeros((block, 2), np.float32)
    r.pending = voice(len(buf), 48000)
    r.render(out)  # first block (switching voices) outside the trace
    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        tracemalloc.reset_peak()
        for _ in range(20):
            r.render(out)
        peak = tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()
    assert peak < 4096, f"render allocated up to {peak} bytes"
