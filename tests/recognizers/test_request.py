"""The one recognition pipeline: a Request's plan (refusals a person understands),
run (the sound decoded a few seconds at a time, cancellable) and edit."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest
import soundfile as sf

from soundsync_tui.audio.source import SoundError, SoundSource, open_sound
from soundsync_tui.model import Link, parse_keyset, parse_track
from soundsync_tui.model.timing import frame_to_sample
from soundsync_tui.recognizers.base import Cancelled
from soundsync_tui.recognizers.registry import Registry
from soundsync_tui.recognizers.request import READ_SECONDS, Request, RequestError, read_mono
from soundsync_tui.recognizers.signal import as_mono

FPS = 24
LINKS = (
    Link("closed", "head", "closed"),
    Link("half", "head", "open"),
    Link("extreme", "head", "wide"),
)
KEYSET = "begin keyset head\n    key open 0\n    key closed 10\n    key wide 20\nend\n"


@pytest.fixture(scope="module")
def registry():
    return Registry()


@pytest.fixture
def sound(tmp_path):
    """Three seconds of stereo at 16 kHz: bursts of a tone with pauses between."""
    rate = 16000
    t = np.arange(rate * 3) / rate
    x = 0.6 * (np.sin(2 * np.pi * 1.5 * t) > 0) * np.sin(2 * np.pi * 200 * t)
    path = tmp_path / "bursts.wav"
    sf.write(path, np.stack([x, 0.5 * x], axis=1).astype(np.float32), rate, subtype="PCM_16")
    return path


def request(path, registry, **changes):
    fields = dict(recognizer="volume", links=LINKS, sound=path, fps=FPS, registry=registry)
    fields.update(changes)
    return Request(**fields)


def test_plan_says_what_will_run(sound, registry):
    plan = request(sound, registry).plan(parse_keyset(KEYSET, "k.keyset"))
    assert (plan.name, plan.start, plan.end, plan.rate, plan.sound_frames) == (
        "volume",
        0,
        71,
        16000,
        72,
    )
    assert plan.whole and plan.samples == (0, 48000) and plan.seconds == 3.0
    assert plan.settings["half_db"] == -26.0 and plan.links == LINKS
    part = request(sound, registry, span=(10, 200), settings={"min_hold": "4"}).plan()
    assert not part.whole and part.samples == (frame_to_sample(10, FPS, 16000), 48000)
    assert part.settings["min_hold"] == 4


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"recognizer": "lipsinc"}, "installed: dialog, onset, phoneme, volume"),
        ({"settings": {"half_db": "9"}}, "half_db must be between -80 and 0, not 9"),
        ({"settings": {"loudness": "1"}}, "volume has no setting 'loudness'"),
        ({"links": LINKS[:1]}, "not linked: half, extreme"),
        ({"mode": "overwrite"}, "mode must be replace or merge"),
        ({"fps": 0}, "frame rate must be a number from 1 to 1000"),
        ({"span": (72, 90)}, "frames 72..90 are past the end of the sound (72 frames)"),
        ({"span": (-1, 5)}, "frames start at 0"),
        ({"span": (9, 5)}, "the range 9..5 is empty"),
        ({"sound": None}, "there is no sound to recognize"),
    ],
)
def test_plan_refuses_with_one_error_type(sound, registry, changes, message):
    req = request(sound, registry, **changes)
    with pytest.raises(RequestError) as info:
        req.plan()
    assert message in str(info.value)
    with pytest.raises(RequestError):
        req.run()  # nothing runs


def test_plan_checks_links_against_the_keyset_file_and_names_unreadable_sounds(
    tmp_path, sound, registry
):
    keyset = parse_keyset(KEYSET.replace("key wide 20", "key grin 20"), "k.keyset")
    with pytest.raises(RequestError, match="has no key 'wide'"):
        request(sound, registry).plan(keyset)
    request(sound, registry).plan()  # without the keyset file only missing links count
    bad = tmp_path / "noise.wav"
    bad.write_bytes(b"RIFF\x00\x00not a wave at all")
    with pytest.raises(RequestError) as info:
        request(bad, registry).plan()
    assert isinstance(info.value.__cause__, SoundError) and "noise.wav" in str(info.value)
    with pytest.raises(RequestError, match="no such file"):
        request(tmp_path / "gone.wav", registry).plan()


class Reads:
    """SoundSource.read wrapped: the number of sample frames of each read."""

    def __init__(self, monkeypatch):
        self.sizes: list[int] = []
        original = SoundSource.read

        def read(src, start=0, end=None, dtype="float32"):
            out = original(src, start, end, dtype)
            self.sizes.append(len(out))
            return out

        monkeypatch.setattr(SoundSource, "read", read)


def test_run_reads_the_span_in_blocks_and_gives_what_the_recognizer_gives(
    tmp_path, monkeypatch, registry
):
    rate = 8000
    rng = np.random.default_rng(5)
    i = np.arange(rate * 20)
    loud = np.where(i // rate % 2, 0.1, 1.0) * (i % rate < 3000)  # loud, soft, pause
    x = (rng.normal(0, 0.2, (len(i), 2)) * loud[:, None]).clip(-1, 1)
    path = tmp_path / "long.wav"
    sf.write(path, x.astype(np.float32), rate, subtype="FLOAT")
    reads = Reads(monkeypatch)
    got = request(path, registry).run()
    block = int(READ_SECONDS * rate)
    assert sum(reads.sizes) == len(x) and max(reads.sizes) == block
    data, _ = sf.read(path, dtype="float32", always_2d=True)
    assert got == registry.load("volume").analyse(data, rate, FPS)
    assert {m.target for m in got.matches} == {"closed", "half", "extreme"}


def test_run_is_cancelled_while_the_sound_is_read(tmp_path, monkeypatch, registry):
    rate = 8000
    path = tmp_path / "long.wav"
    sf.write(path, np.zeros(rate * 30, np.float32), rate)
    reads = Reads(monkeypatch)
    asked = []

    def cancelled():
        asked.append(1)
        return len(asked) > 3

    with pytest.raises(Cancelled):
        request(path, registry).run(cancelled=cancelled)
    assert sum(reads.sizes) == 3 * int(READ_SECONDS * rate)  # three blocks, then stop


def test_read_mono_keeps_one_block_of_all_channels(tmp_path):
    """Ten minutes of stereo: decoding holds the mono result and one block, never the
    whole sound in both channels (which alone is twice the mono result)."""
    rate = 8000
    path = tmp_path / "ten-minutes.wav"
    with sf.SoundFile(path, "w", rate, 2, subtype="PCM_16") as f:
        t = np.arange(rate * 60) / rate
        minute = (0.5 * np.sin(2 * np.pi * 300 * t) * (t % 2 < 1)).astype(np.float32)
        for _ in range(10):
            f.write(np.stack([minute, minute * 0.25], axis=1))
    with open_sound(path) as src:
        n = src.frames
        tracemalloc.start()
        try:
            mono = read_mono(src, 0, n)
            _, peak = tracemalloc.get_traced_memory()
        finally:
            tracemalloc.stop()
        head = as_mono(src.read(0, rate * 5))
    assert len(mono) == n == rate * 600 and mono.dtype == np.float32
    np.testing.assert_array_equal(mono[: rate * 5], head)
    assert peak < mono.nbytes * 1.1  # the whole sound in two channels: 2x, and more


def test_edit_replaces_or_merges_the_span_and_checks_the_track(sound, registry):
    keyset = parse_keyset(KEYSET, "k.keyset")
    before = (
        "fps 24\n\nbegin keytrack head\n    event 20 wide flat 1.0\n"
        "    event 60 wide flat 1.0\nend\n"
    )
    replace = request(sound, registry, span=(10, 40))
    result = replace.run()
    track = parse_track(before)
    replace.edit(result, track, keyset).apply()
    frames = [e.frame for e in track.keytrack("head").events]
    assert 20 not in frames and frames[-1] == 60 and 10 in frames
    merged = parse_track(before)
    request(sound, registry, span=(10, 40), mode="merge").edit(result, merged).apply()
    frames = [e.frame for e in merged.keytrack("head").events]
    assert 20 in frames and 60 in frames and 10 in frames
    with pytest.raises(RequestError, match="the track is at 30 fps, the run at 24"):
        replace.edit(result, parse_track("fps 30\n"))
