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
from soundsync_tui.recognizers.apply import peak_frame_rms, reference_level
from soundsync_tui.recognizers.base import Cancelled, Recognizer, RecognizerError, Result
from soundsync_tui.recognizers.registry import Registry, run_isolated
from soundsync_tui.recognizers.request import Request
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


def write_sound(path, x, rate, channels=2, subtype="PCM_16"):
    data = np.stack([x] * channels, axis=1) if channels > 1 else x
    sf.write(path, data, rate, subtype=subtype)


def test_a_request_over_part_of_the_sound_uses_the_whole_sound(tmp_path, volume):
    x = tone(AMPS)
    path = tmp_path / "s.wav"
    write_sound(path, x, RATE, channels=1, subtype="FLOAT")  # the very samples of x
    a, b = QUIET
    keyset = parse_keyset(KEYSET, "m.keyset")
    SetRecognizerConfig(keyset, "volume", {}, LINKS).apply()
    whole_track = parse_track("fps 24\n")
    whole = Request(volume, {}, LINKS, path, None, FPS)
    whole.edit(whole.run(), whole_track, keyset).apply()
    part_track = parse_track("fps 24\n")
    history = History()
    part = Request(volume, {}, LINKS, path, (a, b), FPS)
    history.do(part.edit(part.run(), part_track, keyset))
    expected = track_poses(whole_track, a, b)
    assert set(expected) == {"closed", "open"}
    assert track_poses(part_track, a, b) == expected
    old = poses(volume.recognize(piece(x, a, b), RATE, FPS), a, b, offset=a)
    assert [KEY[t] for t in old] != expected


@pytest.mark.parametrize("rate", [16000, 44100])
def test_the_editor_path_reads_the_part_and_measures_the_whole(tmp_path, volume, rate):
    """``Request.run`` is what the recognizer screen's worker runs."""
    x = tone(AMPS, rate)
    path = tmp_path / "loud-then-quiet.wav"
    write_sound(path, x, rate)
    a, b = QUIET
    whole = Request(volume, {}, LINKS, path, (0, len(AMPS) - 1), FPS).run()
    expected = poses(whole.matches, a, b)
    assert set(expected) == {"closed", "half"}
    part = Request(volume, {}, LINKS, path, (a, b), FPS)
    assert poses(part.run().matches, a, b, offset=a) == expected
    data, _ = sf.read(path, dtype="float32", always_2d=True)
    old = volume.analyse(piece(data, a, b, rate), rate, FPS)
    assert poses(old.matches, a, b, offset=a) != expected
    with pytest.raises(Cancelled):
        part.run(cancelled=lambda: True)


async def test_the_screen_judges_a_selection_against_the_whole_sound(tmp_path, monkeypatch):
    """Through the editor: a selection over the quiet part, run with volume on the
    recognizer screen, gets the events the whole sound gives there (computed here
    from the samples, with the whole sound's loudest frame), not those of the part
    judged against its own loudest frame."""
    from textual.widgets import OptionList

    from soundsync_tui.recognizers.signal import frame_rms
    from tests.editor.conftest import make

    for name in ("SOUNDSYNC_TUI_STATE", "XDG_CONFIG_HOME", "XDG_CACHE_HOME"):
        monkeypatch.setenv(name, str(tmp_path / name.lower()))
    folder = tmp_path / "quiet"
    folder.mkdir()
    x = tone(AMPS)
    write_sound(folder / "s.wav", x, RATE, channels=1)
    links = "".join(f"    link {lk.target} {lk.keyset} {lk.key}\n" for lk in LINKS)
    (folder / "s.keyset").write_text(KEYSET + "\nbegin recognizer volume\n" + links + "end\n")
    (folder / "s.track").write_text("sound s.wav\nfps 24\n")
    app, services = make(folder / "s.track", "--keyset", str(folder / "s.keyset"), "--no-images")
    s = services.session
    a, b = QUIET
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.pause()
        await app.workers.wait_for_complete()  # the waveform is read
        await pilot.pause()
        await pilot.press("L", *["l"] * 8, "v", "L", "L", "L", *["l"] * 5, "v")
        assert s.selection.normalized() == (a, b)
        await pilot.press("R")
        await pilot.pause()
        screen = app.screen
        assert type(screen).__name__ == "RecognizeScreen"
        olist = screen.query_one("#recognizers", OptionList)
        olist.highlighted = screen.registry.names().index("volume")
        await pilot.pause()
        assert screen.name_chosen == "volume"
        await pilot.click("#run")
        await pilot.pause()
        await app.workers.wait_for_complete()
        await pilot.pause()
        await pilot.pause()
        assert type(app.screen).__name__ == "EditorScreen"
        got = [(e.frame, e.key, e.value) for e in s.track.keytrack("head").events]
    # independently: soundfile's samples, the loudest frame of all of them
    data, _ = sf.read(folder / "s.wav", dtype="float32")
    reference = float(frame_rms(data, RATE, FPS).max())
    i, j = frame_to_sample(a, FPS, RATE), frame_to_sample(b + 1, FPS, RATE)
    volume = Registry().load("volume")
    want = volume.analyse(data[i:j], RATE, FPS, reference=reference).matches
    assert got == [(float(m.frame + a), KEY[m.target], round(m.strength, 4)) for m in want]
    assert {k for _, k, _ in got} == {"closed", "open"}  # never "extreme" (wide) here
    alone = volume.analyse(data[i:j], RATE, FPS).matches  # the part against itself
    assert "extreme" in {m.target for m in alone}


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
