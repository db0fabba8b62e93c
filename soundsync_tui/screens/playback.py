"""The sound under the editor: the waveform pyramid (built in a worker, with
progress, while the lanes are already usable) and the player (play, loop,
fast, reverse, scrub), moving the playhead while it plays.

Playback reads the playhead, selection, visible span and fps from the session
and the viewport, and keeps what it has to show in a :class:`PlaybackStatus`;
it never looks up a widget: the screen's ``show_playback()`` hands the status
to the information bar and the timeline."""

from __future__ import annotations

import contextlib
import threading
from dataclasses import dataclass

from ..model import timing
from ..model.text import shown


@dataclass
class PlaybackStatus:
    """What the playback shows: the audio state (information bar) and the
    waveform (timeline), under the names those widgets use."""

    audio: str = "audio off"
    playing: str = ""
    modes: str = ""  # loop, rev, x1.25, scrub: the ones on
    wave_status: str | None = "no sound"
    wave_columns: object = None
    wave_version: int = 0
    show: object = None  # the screen's show_playback

    def refresh(self) -> None:
        """Have the status shown."""
        if self.show is not None:
            self.show()


class Playback:
    def __init__(self, services, screen):
        self.services = services
        self.screen = screen
        self.session = services.session
        self.view = services.viewport
        self.status = PlaybackStatus(show=getattr(screen, "show_playback", None))
        self.pyramid = None
        self.source = None
        self.loop = False
        self.fast = False
        self.reverse = False
        self.scrub = False
        self._cancel = threading.Event()
        self._timer = None
        self._samples = None

    @property
    def player(self):
        return self.services.player

    # -- start-up -------------------------------------------------------------
    def start(self) -> None:
        info = tl = self.status
        info.audio = "audio: starting…" if self.player is None else self._audio_text()
        if self.services.sound_path is None:
            tl.wave_status = shown(self.services.sound_problem or "no sound")
        else:
            tl.wave_status = "reading the sound…"
        self.status.refresh()
        # one worker, in order: the sound and its waveform first, then PortAudio
        # (two threads importing the audio modules at once can deadlock)
        # (after the first frame: its imports would hold the interpreter meanwhile)
        self.screen.call_after_refresh(
            self.screen.run_worker, self._startup, thread=True, exclusive=True, group="sound"
        )

    def _startup(self) -> None:
        # a closed playback (the screen went on to another session) does nothing
        if self._cancel.is_set():
            return
        if self.services.sound_path is not None:
            self._load()
        if self._cancel.is_set():
            return
        if self.player is None and self.services.player_factory is not None:
            self._open_player()

    def _open_player(self) -> None:
        try:
            player = self.services.player_factory()
        except Exception as exc:  # no sound is normal; say why
            from ..audio.silent import SilentPlayer

            player = SilentPlayer(str(exc))
        self.screen.app.call_from_thread(self._player_ready, player)

    def _player_ready(self, player) -> None:
        if self._cancel.is_set():  # closed meanwhile: this player is nobody's
            with contextlib.suppress(Exception):
                player.close()
            return
        self.services.player = player
        if self._samples is not None:
            player.load(*self._samples)
        self.status.audio = self._audio_text()
        self.status.refresh()
        self.screen.changed(follow=False)

    def _flags(self) -> list[str]:
        return [
            n
            for n, on in (
                ("loop", self.loop),
                ("x1.25", self.fast),
                ("rev", self.reverse),
                ("scrub", self.scrub),
            )
            if on
        ]

    def _audio_text(self) -> str:
        """The audio state; with audio on, the modes that are on."""
        self.status.modes = " ".join(self._flags())  # shown with the audio off too
        p = self.player
        if p is None or not p.available:
            return f"audio off: {getattr(p, 'reason', 'no player')}"
        flags = self._flags()
        return "audio on" + (f" ({', '.join(flags)})" if flags else "")

    def _load(self) -> None:
        from ..audio.peaks_cache import load_or_build_pyramid
        from ..audio.source import SoundError, open_sound

        app = self.screen.app
        try:
            source = open_sound(self.services.sound_path)
        except SoundError as exc:
            app.call_from_thread(self._failed, str(exc))
            return
        except OSError as exc:
            app.call_from_thread(self._failed, f"cannot read the sound: {exc}")
            return

        def progress(fraction: float) -> None:
            app.call_from_thread(self._progress, fraction)

        try:
            pyramid = load_or_build_pyramid(
                self.services.sound_path, progress=progress, cancel=self._cancel, source=source
            )
        except Exception as exc:  # shown to the user, the editor goes on
            app.call_from_thread(self._failed, f"waveform: {exc}")
            return
        try:
            samples = source.read(0, None, dtype="int16")  # half the memory of float32
        except Exception:  # the waveform still shows; playing says why
            samples = None
        app.call_from_thread(self._loaded, source, pyramid, samples)

    def _progress(self, fraction: float) -> None:
        if self._cancel.is_set():
            return
        tl = self.status
        tl.wave_status = f"computing the waveform… {fraction:.0%}"
        tl.wave_version += 1
        tl.refresh()

    def _failed(self, reason: str) -> None:
        from ..loading import open_ended

        if self._cancel.is_set():
            return

        open_ended(self.session, sound=False)  # edited as without a sound
        tl = self.status
        tl.wave_status = shown(reason)  # it names the file: text from the track
        tl.wave_version += 1
        tl.refresh()

    def _loaded(self, source, pyramid, samples) -> None:
        if self._cancel.is_set():
            return
        self.source, self.pyramid = source, pyramid
        s = self.session
        s.sound_frames = source.frames_at(s.fps)
        if samples is not None:
            self._samples = (samples, source.rate)
            if self.player is not None:
                self.player.load(samples, source.rate)
        self.view.set_length(s.length)
        self.view_changed()
        problem = getattr(pyramid, "problem", None)
        if problem:
            s.message = f"sound: {problem}"
        self.status.audio = self._audio_text()
        self.status.refresh()
        self.screen.changed(follow=False)

    # -- waveform ----------------------------------------------------------------
    def view_changed(self) -> None:
        tl = self.status
        if self.pyramid is None:
            return
        v, s = self.view, self.session
        rate = self.source.rate
        start = max(0, timing.frame_to_sample(v.first, s.fps, rate))
        end = timing.frame_to_sample(v.last, s.fps, rate)
        if end <= start:
            end = start + 1
        tl.wave_columns = self.pyramid.columns(start, end, v.width)
        tl.wave_status = None
        tl.wave_version += 1
        tl.refresh()

    # -- playing -------------------------------------------------------------------
    def _rate(self) -> int | None:
        return self.source.rate if self.source is not None else None

    def play_view(self) -> None:
        s, v = self.session, self.view
        if self.player is not None and self.player.playing:
            self.stop()
            return
        if s.selection is not None:
            a, b = s.selection.normalized()
        else:
            a, b = v.visible_frames()
        self._play(a, b + 1)

    def play_from(self) -> None:
        if self.player is not None and self.player.playing:
            self.stop()
            return
        self._play(self.session.playhead, self.session.length)

    def _play(self, a: int, b: int) -> None:
        rate = self._rate()
        info = self.status
        if self.player is None or rate is None:
            self.session.message = "no sound to play"
            self.screen.changed(follow=False)
            return
        fps = self.session.fps
        start, end = timing.frame_to_sample(a, fps, rate), timing.frame_to_sample(b, fps, rate)
        self.player.play(
            start, end, loop=self.loop, speed=1.25 if self.fast else 1.0, reverse=self.reverse
        )
        info.playing = "▶ playing" if not self.reverse else "◀ playing"
        info.refresh()
        if self._timer is None:
            self._timer = self.screen.set_interval(1 / 30, self._tick)
        self.screen.changed(follow=False)

    def _tick(self) -> None:
        p, rate = self.player, self._rate()
        if p is None or rate is None:
            return
        if not p.playing:
            self.stop()
            return
        frame = timing.sample_to_frame(p.position, self.session.fps, rate)
        if frame != self.session.playhead:
            self.session.move_to(frame)
            self.screen.changed()

    def stop(self) -> None:
        if self.player is not None:
            self.player.stop()
        if self._timer is not None:
            self._timer.stop()
            self._timer = None
        self.status.playing = ""
        self.status.refresh()
        self.screen.changed(follow=False)

    def toggle(self, what: str) -> None:
        setattr(self, what, not getattr(self, what))
        self.session.message = f"{what} {'on' if getattr(self, what) else 'off'}"
        self.status.audio = self._audio_text()
        self.status.refresh()
        self.screen.changed(follow=False)

    def stepped(self) -> None:
        """The playhead moved by a key: scrub that frame when scrubbing is on."""
        if self.scrub:
            self.scrub_now()

    def scrub_now(self) -> None:
        if self.player is None or self._rate() is None:
            return
        self.player.scrub(self.session.playhead, self.session.fps)

    def close(self) -> None:
        self._cancel.set()
        self.status.show = None  # a closed playback never touches the screen again
        if self._timer is not None:  # nor does its playing's tick
            self._timer.stop()
            self._timer = None
        if self.player is not None:
            try:
                self.player.stop()
                self.player.close()
            except Exception:  # quitting anyway
                pass
