"""The decoder that only extracts features (the cepstral mean dialog normalises
with, the cepstra phoneme scores) searches as little as it can: the same mean and
cepstra as the plain narrow-beam decoder it replaces (issue #14, batch speed)."""

from __future__ import annotations

import numpy as np
import pytest

from soundsync_dev.evaluation.corpus import spoken
from soundsync_tui.recognizers import sphinx, sphinx_model

# the front-end decoder before: a phone loop with narrow beams, every Gaussian scored
BEFORE = (("beam", 1e-2), ("pbeam", 1e-2), ("wbeam", 1e-2))


@pytest.fixture(scope="module")
def pcms():
    texts = [("The birch canoe slid on the smooth planks.", "en-us"), ("Bob, map!", "en")]
    return [sphinx.prepare(u.samples, u.rate) for u in (spoken(t, v) for t, v in texts)]


def test_the_cepstral_mean_is_the_plain_decoders(pcms):
    before = sphinx._decoder("allphone", BEFORE)
    assert dict(sphinx.FRONT_END_ONLY)["topn"] == 1  # it does score less
    for pcm in pcms:
        with sphinx._lock:
            cepstra, mean = sphinx._front_end.__wrapped__(pcm)
            assert mean == sphinx.cmn_with(before, pcm)
        assert len(mean.split(",")) == 13
        assert np.array_equal(cepstra, sphinx.cepstra(pcm))  # the one pass makes both


def test_the_cepstra_are_the_plain_decoders(pcms, tmp_path):
    before = sphinx._decoder("allphone", (*BEFORE, ("mfclogdir", str(tmp_path))))
    for pcm in pcms:
        ours = sphinx.cepstra(pcm)
        with sphinx._lock:
            before.reinit_feat()
            before.start_utt()
            before.process_raw(pcm, no_search=True, full_utt=True)
            before.end_utt()
        (log,) = [p for p in tmp_path.iterdir() if p.suffix == ".mfc"]
        theirs = sphinx_model.read_cepstra(log)
        log.unlink()
        assert ours.shape == theirs.shape and ours.shape[0] > 50
        assert np.array_equal(ours, theirs)


def test_the_logs_are_written_in_memory_where_there_is_such_a_folder(monkeypatch, tmp_path):
    """Each sound's front end is logged into a folder made and removed for it: in
    /dev/shm (a folder made and removed on ext4 costs milliseconds a sound)."""
    import os
    import tempfile

    folder = sphinx._score_dir(os.getpid(), "probe-memory")
    if os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK):
        assert os.path.dirname(folder) == "/dev/shm"
    assert not os.path.exists(folder)  # made only while a decode logs into it
    monkeypatch.setattr(sphinx, "MEMORY_DIR", str(tmp_path / "none"))
    other = sphinx._score_dir(os.getpid(), "probe-disk")
    assert os.path.dirname(other) == tempfile.gettempdir()
