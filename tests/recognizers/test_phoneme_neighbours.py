"""The phoneme recognizer's decision over neighbouring frames (``neighbours``) and
its replay from cached evidence (soundsync_dev/evaluation/replay.py)."""

import numpy as np

from soundsync_dev.evaluation import replay
from soundsync_dev.evaluation.closure_cache import Item, pieces_of
from soundsync_tui.recognizers import phoneme
from soundsync_tui.recognizers.registry import Registry
from soundsync_tui.recognizers.shape_posteriors import choose, most_probable, with_neighbours

FPS = 24


def shapes(rows):
    """``(frames, 9)`` probabilities, one row a frame, each row ``{shape: p}``."""
    out = np.zeros((len(rows), 9))
    for f, row in enumerate(rows):
        for s, p in row.items():
            out[f, "ABCDEFGHX".index(s)] = p
    return out


def test_a_one_frame_flicker_needs_more_than_its_neighbours_doubt():
    # frame 2 leans to C (0.55 against 0.45) between two frames sure of B
    probs = shapes([{"B": 1}, {"B": 0.9, "C": 0.1}, {"C": 0.55, "B": 0.45}, {"B": 0.9, "C": 0.1}])
    assert most_probable(probs, "rhubarb") == list("BBCB")
    assert choose(probs, "rhubarb", 0.0, "A") == list("BBCB")  # 0: each frame alone
    assert choose(probs, "rhubarb", 0.4, "A") == list("BBBB")
    # a frame far surer of itself keeps its shape
    sure = shapes([{"B": 1}, {"B": 1}, {"C": 0.95, "B": 0.05}, {"B": 1}])
    assert choose(sure, "rhubarb", 0.4, "A") == list("BBCB")


def test_a_frame_most_probably_closed_stays_closed_and_silence_stays_rest():
    probs = shapes([{"C": 1}, {"A": 0.5, "C": 0.5 - 1e-3}, {"C": 1}, {}, {}])
    assert choose(probs, "rhubarb", 0.0, "A") == list("CACXX")
    assert choose(probs, "rhubarb", 1.0, "A") == list("CACXX")  # nothing heard: rest
    smoothed = with_neighbours(probs, 0.5)
    assert np.allclose(smoothed[0], probs[0] + 0.5 * probs[1])
    assert np.allclose(smoothed[2], probs[2] + 0.5 * probs[1])  # frame 3 heard nothing
    assert not smoothed[3:].any()
    preston = np.zeros((3, 10))
    preston[:, 4] = 1.0  # etc
    preston[1, 7] = 1.1  # MBP, Preston Blair's closed shape
    assert choose(preston, "preston", 1.0, "MBP") == ["etc", "MBP", "etc"]


def test_the_setting_is_read_and_its_default_is_the_config_default():
    spec = Registry().load("phoneme").spec
    assert spec.resolve(None)["neighbours"] == phoneme.NEIGHBOURS == 0.4
    probs = shapes([{"B": 1}, {"C": 0.55, "B": 0.45}, {"B": 1}])
    peaks = np.zeros(0, dtype=np.int64)
    assert phoneme.decided_frames(probs, peaks, {"neighbours": 0.0}) == list("BCB")
    assert phoneme.decided_frames(probs, peaks, {}) == list("BBB")
    assert phoneme.decided_frames(probs, np.array([1]), {}) == list("BAB")


def test_the_replay_from_cached_evidence_is_the_recognizer(hello):
    item = Item(hello, "en-us", pieces_of(hello.samples, hello.rate))
    rec = Registry().load("phoneme")
    for settings in ({}, {"neighbours": 0.0}, {"closure_rise": 1.01, "neighbours": 1.0}):
        assert replay.matches(item, FPS, settings) == rec.recognize(
            hello.samples, hello.rate, FPS, settings
        )
    result = replay.score_items([item], lambda it: replay.matches(it, FPS))
    score, (shown, total), (made, truth, speech) = result["all"]
    assert result["en-us"][0].tolerant == score.tolerant and score.frames > 40
    assert total >= 1 and made > 0 and truth > 0 and speech > 1
    assert "en-us" in replay.summary(result)


def test_the_evidence_cache_is_keyed_by_the_code_that_made_it(tmp_path, monkeypatch):
    """A cache made before a change to the recognizers or to the evaluation modules
    that make the evidence and the classifiers is not replayed after it."""
    from types import SimpleNamespace

    from soundsync_dev.evaluation import closure_cache

    (tmp_path / "phoneme.py").write_text("A = 1\n")
    (tmp_path / "phoneme.config").write_text("setting x\n")
    (tmp_path / "notes.txt").write_text("not code\n")
    monkeypatch.setattr(
        closure_cache, "phoneme", SimpleNamespace(__file__=str(tmp_path / "phoneme.py"))
    )
    first = closure_cache.code_version()
    assert closure_cache.code_version() == first
    (tmp_path / "notes.txt").write_text("still not code\n")
    assert closure_cache.code_version() == first
    (tmp_path / "phoneme.config").write_text("setting y\n")
    changed = closure_cache.code_version()
    assert changed != first
    (tmp_path / "phone_loop.py").write_text("B = 2\n")
    assert closure_cache.code_version() not in (first, changed)
    # and the evaluation's own modules that make the corpora and the classifiers
    here = tmp_path / "evaluation"
    here.mkdir()
    for name in closure_cache._MADE_BY:
        (here / name).write_text(f"# {name}\n")
    monkeypatch.setattr(closure_cache, "__file__", str(here / "closure_cache.py"))
    before = closure_cache.code_version()
    (here / "corpus.py").write_text("SENTENCES = ('one more',)\n")
    assert closure_cache.code_version() != before
