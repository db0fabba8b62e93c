import numpy as np

from soundsync_dev.evaluation.espeak import synthesize


def test_espeak_reports_phonemes_with_their_audio_positions(hello):
    assert hello.rate == 22050
    assert 1.5 < hello.duration < 4.0
    names = [p.name for p in hello.phonemes]
    assert names[:4] == ["h", "@", "l", "oU"]
    starts = [p.start for p in hello.phonemes]
    assert starts == sorted(starts)
    assert hello.phonemes[-1].end <= hello.duration + 1e-9
    assert [w for w, _ in hello.words][:3] == ["Hello", "world", "this"]
    # the audio is loud where espeak says a vowel is, quiet in the pause after "world"
    x, r = hello.samples, hello.rate
    vowel = next(p for p in hello.phonemes if p.name == "oU")
    pause = next(p for p in hello.phonemes if p.name == "_:")
    loud = np.sqrt(np.mean(x[int(vowel.start * r) : int(vowel.end * r)] ** 2))
    quiet = np.sqrt(np.mean(x[int(pause.start * r) + 200 : int(pause.end * r)] ** 2))
    assert loud > 20 * quiet


def test_rate_setting_changes_the_timing():
    slow = synthesize("one two three", rate_wpm=100)
    fast = synthesize("one two three", rate_wpm=250)
    assert slow.duration > 1.5 * fast.duration
