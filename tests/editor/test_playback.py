"""The editor's playback keys drive the player with the right sample ranges
(a capturing player here; tests/audio proves the real PortAudio player)."""

import soundfile as sf

from soundsync_dev.fake_player import FakePlayer
from soundsync_tui.app import make_app
from soundsync_tui.loading import load_session
from soundsync_tui.model import timing


def _app(track, *extra):
    players = []

    def factory(device):
        players.append(FakePlayer())
        return players[-1]

    services = load_session([str(track), *extra], make_player=factory)
    return make_app(services), services, players


async def _ready(pilot):
    await pilot.pause()
    await pilot.app.workers.wait_for_complete()
    await pilot.pause()


async def test_space_plays_the_selection_with_loop_fast_reverse(demo):
    app, services, players = _app(demo)
    rate = sf.info(str(demo.parent / "sound" / "frog.wav")).samplerate
    async with app.run_test(size=(120, 40)) as pilot:
        await _ready(pilot)
        player = players[0]
        assert player.calls[0][0] == "load"
        await pilot.press("v", "L", "v")  # frames 0..10
        await pilot.press("o", "f", "r", "space")
        play = [c for c in player.calls if c[0] == "play"][-1]
        assert play[1:3] == (0, timing.frame_to_sample(11, 24, rate))
        assert play[3:] == (True, 1.25, True)
        await pilot.press("space")
        assert player.calls[-1] == ("stop",)


async def test_space_without_selection_plays_the_visible_part(demo):
    app, services, players = _app(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await _ready(pilot)
        await pilot.press("space")
        play = [c for c in players[0].calls if c[0] == "play"][-1]
        first, last = services.viewport.visible_frames()
        rate = players[0].rate
        assert play[1] == timing.frame_to_sample(first, 24, rate)
        # the view reaches past the sound's end; the player stops at the end
        assert play[2] == min(timing.frame_to_sample(last + 1, 24, rate), players[0].length)


async def test_scrub_plays_each_step(demo):
    app, services, players = _app(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await _ready(pilot)
        await pilot.press("right")  # scrub off: nothing
        assert not [c for c in players[0].calls if c[0] == "scrub"]
        await pilot.press("s", "right", "right", "left")
        scrubs = [c[1] for c in players[0].calls if c[0] == "scrub"]
        assert scrubs == [2, 3, 2]


async def test_no_audio_says_why_and_editing_works(demo):
    from soundsync_tui.widgets.infobar import InfoBar

    services = load_session([str(demo), "--no-audio"])
    app = make_app(services)
    async with app.run_test(size=(120, 40)) as pilot:
        await _ready(pilot)
        assert "audio off: --no-audio" in app.screen.query_one(InfoBar).audio
        await pilot.press("1")
        assert services.session.track.keytrack("head").event_at(0).key == "open"
