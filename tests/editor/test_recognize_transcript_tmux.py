"""End to end in a real terminal: the dialog recognizer run in the editor on the
demo's sound with no transcript beside it asks for the words; they are typed
into the prompt, the run is applied, saved, and on disk, and the words saved
as frog.txt when asked (tmux send-keys and capture-pane, the real dialog recognizer)."""

from __future__ import annotations

import re

import pytest

from soundsync_dev.tmux_pane import Pane, wait

pytestmark = pytest.mark.usefixtures("tmux")  # tests/conftest.py: fails under CI without it

LINE = "Ribbit. I am the frog, and I sing all night long."


def test_type_the_transcript_in_the_prompt_in_tmux(shipped):
    track = shipped / "frog.track"
    (shipped / "sound" / "frog.txt").unlink()
    text = track.read_text()
    text = re.sub(r"begin marktrack\n.*?end marktrack\n\n", "", text, flags=re.S)
    assert "mark " not in text and "begin recognizer dialog" in text
    track.write_text(text)
    pane = Pane(shipped, ["frog.track", "--no-audio", "--no-images"])
    screen, keys = pane.screen, pane.keys

    try:
        assert wait(lambda: "frame 0" in screen() and "head" in screen()), screen()
        keys("R")
        assert wait(lambda: "Recognize frames" in screen()), screen()
        # the track's first recognizer block is dialog's: it is the one chosen
        assert wait(lambda: "PocketSphinx" in screen()), screen()
        keys("C-r")
        assert wait(lambda: "needs the words spoken" in screen(), 60), screen()
        assert "frog.wav has no frog.txt beside it" in screen()
        keys(LINE, literal=True)
        assert wait(lambda: "night long." in screen()), screen()
        keys("Enter")
        # the run done, the typed words are offered a place beside the sound
        assert wait(lambda: "Save frog.txt" in screen(), 120), screen()
        assert not (shipped / "sound" / "frog.txt").exists()
        keys("Enter")  # Save frog.txt
        assert wait(lambda: "recognize dialog" in screen(), 20), screen()
        assert "[+]" in screen()
        keys("C-s")
        assert wait(lambda: "saved frog.track" in screen()), screen()
        keys("q")
        assert wait(lambda: "EDITOR-EXIT 0" in screen()), screen()
    finally:
        pane.close()
    saved = track.read_text()
    marks = re.findall(r"^\s*mark (\d+) (\S)$", saved, flags=re.M)
    initials = iter("RIatfaIsanl")
    assert len(marks) >= 6 and marks[0] == ("0", "R")
    assert all(ch in initials for _, ch in marks)  # the typed words' initials, in order
    assert (shipped / "sound" / "frog.txt").read_text() == LINE + "\n"
