import numpy as np

from soundsync_dev.evaluation.espeak import PhonemeSegment, Utterance
from soundsync_dev.evaluation.scoring import (
    matches_to_frames,
    reference_frames,
    score,
    score_matches,
)
from soundsync_tui.recognizers.base import Match


def utterance():
    # 10 frames at 10 fps: silence, "m" 0.1-0.3, "A:" 0.3-0.7, pause
    segs = [
        PhonemeSegment("m", 0.1, 0.3),
        PhonemeSegment("A:", 0.3, 0.7),
        PhonemeSegment("_:", 0.7, 1.0),
    ]
    return Utterance("ma", np.zeros(1000, np.float32), 1000, segs, [("ma", 0.1)])


def test_reference_frames_come_from_the_phoneme_under_each_frame():
    assert reference_frames(utterance(), 10) == list("XAADDDDXXX")


def test_matches_hold_until_the_next():
    ms = [Match(1, "A"), Match(3, "D"), Match(7, "X")]
    assert matches_to_frames(ms, 10, "X") == list("XAADDDDXXX")


def test_exact_and_tolerant_accuracy_and_confusion():
    truth = list("XAADDDDXXX")
    late = list("XXAADDDDXX")  # every boundary one frame late
    s = score(truth, late)
    assert s.frames == 10
    assert s.exact == 7
    assert s.tolerant == 10
    assert s.confusion[("A", "X")] == 1
    wrong = list("XBBDDDDXXX")
    assert score(truth, wrong).accuracy == 0.8
    assert "true\\pred" in s.confusion_table()


def test_score_matches_end_to_end():
    s = score_matches(utterance(), [Match(0, "X"), Match(1, "A"), Match(3, "D"), Match(7, "X")], 10)
    assert s.exact_accuracy == 1.0
