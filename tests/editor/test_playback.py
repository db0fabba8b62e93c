"""The editor's playback keys drive the player with the right sample ranges
(a capturing player here; tests/audio proves the real PortAudio player)."""

import soundfile as sf

from soundsync_dev.fake_player import FakePlayer
from soundsync_dev.settle import started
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


async def test_space_plays_the_selection_with_loop_fast_reverse(demo):
    app, services, players = _app(demo)
    rate = sf.info(str(demo.parent / "sound" / "frog.wav")).samplerate
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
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
        await started(pilot)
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
        await started(pilot)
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
        await started(pilot)
        assert "audio off: --no-audio" in app.screen.query_one(InfoBar).audio
        await pilot.press("1")
        assert services.session.track.keytrack("head").event_at(0).key == "open"


def test_playback_reads_session_and_viewport_and_never_looks_up_a_widget(demo):
    """Playback driven by a screen that has no widgets at all: what it shows
    is in its status, handed over through ``show_playback``."""
    from soundsync_tui.screens.playback import Playback

    app_, services, players = _app(demo)
    shown = []

    class Timer:
        def stop(self):
            pass

    class App:
        def call_from_thread(self, fn, *args):
            return fn(*args)

    class BareScreen:  # no query_one, no timeline, no view: only what Playback may use
        app = App()

        def run_worker(self, fn, **kw):
            fn()

        def call_after_refresh(self, fn, *args, **kw):  # the worker starts after the first frame
            fn(*args, **kw)

        def set_interval(self, interval, callback):
            return Timer()

        def changed(self, follow=True):
            pass

        def show_playback(self):
            st = playback.status
            shown.append((st.audio, st.playing, st.wave_status, st.wave_version))

    playback = Playback(services, BareScreen())
    playback.start()
    st = playback.status
    assert st.wave_status is None and st.wave_columns is not None and st.wave_version >= 1
    assert len(st.wave_columns[0]) == services.viewport.width
    assert st.audio == "audio on" and shown[-1][0] == "audio on"
    services.session.select(0, 10)
    playback.toggle("loop")
    assert st.audio == "audio on (loop)"
    playback.play_view()
    rate = players[0].rate
    play = [c for c in players[0].calls if c[0] == "play"][-1]
    assert play[1:4] == (0, timing.frame_to_sample(11, 24, rate), True)
    assert st.playing == "▶ playing" and shown[-1][1] == "▶ playing"
    playback.stop()
    assert st.playing == "" and shown[-1][1] == ""
    services.session.clear_selection()
    services.viewport.zoom_in(0)
    before = st.wave_version
    playback.view_changed()
    assert st.wave_version == before + 1 and shown[-1][3] == before + 1
    playback.close()


async def test_the_widgets_show_the_playback_status(demo):
    from soundsync_tui.widgets.infobar import InfoBar

    app, services, players = _app(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        status = app.screen.playback.status
        info, tl = app.screen.query_one(InfoBar), app.screen.timeline
        assert info.audio == status.audio == "audio on"
        assert tl.wave_columns is status.wave_columns and tl.wave_version == status.wave_version
        await pilot.press("space")
        assert info.playing == status.playing == "▶ playing"
        await pilot.press("plus")
        assert tl.wave_columns is status.wave_columns and tl.wave_version == status.wave_version


async def test_a_closed_playback_never_touches_the_screen_again(demo):
    """A restored journal recomposes the editor for a new session while the old
    playback's sound worker may still post back (CI saw the app die of
    NoMatches 'Timeline' in show_playback): the old one stays quiet, a player
    it opens late is closed, and the status shown is the new playback's."""
    app, services, players = _app(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        editor = app.screen
        old = editor.playback
        source, pyramid, samples = old.source, old.pyramid, old._samples
        await pilot.press("space")  # playing: the old playback's tick runs
        assert old._timer is not None
        editor.reload(services)
        assert old._timer is None  # its tick stopped with it
        await started(pilot)
        assert editor.playback is not old
        old.status.wave_status = "stale"
        old.status.refresh()  # shown nowhere
        old._loaded(source, pyramid, samples[0] if samples else None)
        old._progress(0.5)
        late, closed = FakePlayer(), []
        late.close = lambda: closed.append(True)
        old._player_ready(late)  # a player opened after the close
        assert closed == [True] and late.calls == []
        assert services.player is not late
        await pilot.pause()
        assert "stale" not in str(editor.timeline.wave_status)
        assert "computing" not in str(editor.timeline.wave_status)
        editor.show_playback()  # the live one still shows


async def test_the_playback_status_waits_while_the_screen_is_recomposed(demo):
    app, services, players = _app(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        editor = app.screen
        await editor.timeline.remove()  # as during a recompose
        editor.show_playback()  # no NoMatches: nothing to show it on yet
