"""The pyramid against a brute-force numpy reference, and its on-disk cache."""

from __future__ import annotations

import threading

import numpy as np
import pytest
from audio_testutil import write_wav
from hypothesis import given, settings
from hypothesis import strategies as st

from soundsync_tui.audio import peaks_build, peaks_cache
from soundsync_tui.audio.peaks import BASE, FACTOR, Cancelled, Pyramid
from soundsync_tui.audio.peaks_build import build_pyramid
from soundsync_tui.audio.source import open_sound


def reference(data, nominal, edges, frames):
    """Per-column min/max/RMS over all channels of data[a:b]; a frame for an empty column
    inside the sound, 0 for a column wholly outside it (judged on the unclipped edges)."""
    n = len(edges) - 1
    out = np.zeros((3, n))
    for i in range(n):
        if nominal[i] >= frames or max(nominal[i + 1], nominal[i] + 1) <= 0:
            continue
        a, b = int(edges[i]), int(edges[i + 1])
        b = max(b, a + 1)
        seg = data[a:b].astype(np.float64)
        out[:, i] = seg.min() / 32768, seg.max() / 32768, np.sqrt(np.mean(seg**2)) / 32768
    return out


def nominal_edges(start, end, n, frames):
    return np.clip(start + (np.arange(n + 1) * (end - start)) // n, 0, frames)


def check(pyr, data, start, end, n):
    mins, maxs, rms = pyr.columns(start, end, n)
    assert mins.shape == maxs.shape == rms.shape == (n,)
    if end - start >= BASE * n:
        edges = pyr.column_edges(start, end, n)
        nominal = nominal_edges(start, end, n, len(data))
        # rounded to the base grid, at most half a bucket away
        assert np.all(np.abs(edges - nominal) <= BASE // 2)
        assert np.all((edges % BASE == 0) | (edges == len(data)))
        raw = start + (np.arange(n + 1) * (end - start)) // n
        unclipped = (raw + BASE // 2) // BASE * BASE
    else:
        edges = nominal_edges(start, end, n, len(data))
        unclipped = start + (np.arange(n + 1) * (end - start)) // n
    ref = reference(data, unclipped, edges, len(data))
    np.testing.assert_array_equal(mins, ref[0].astype(np.float32))
    np.testing.assert_array_equal(maxs, ref[1].astype(np.float32))
    np.testing.assert_allclose(rms, ref[2], rtol=1e-5, atol=1e-7)


@pytest.fixture(scope="module")
def signals(tmp_path_factory):
    """Random stereo noise, a mono sine with a single spike, a mono file of one bucket + 1."""
    d = tmp_path_factory.mktemp("sig")
    rng = np.random.default_rng(3)
    noise = rng.integers(-32768, 32768, size=(BASE * FACTOR**3 + 12_345, 2), dtype=np.int16)
    t = np.arange(300_001)
    sine = (np.sin(t / 50.0) * 12000).astype(np.int16)
    sine[123_457] = 32767  # a one-sample spike must show at every zoom
    sine[200_003] = -32768
    tiny = rng.integers(-2000, 2000, size=(BASE + 1,), dtype=np.int16)
    out = {}
    for name, data in (("noise", noise), ("sine", sine), ("tiny", tiny)):
        path = write_wav(d / f"{name}.wav", data)
        src = open_sound(path)
        out[name] = (src, data.reshape(len(data), -1))
    return out


@pytest.mark.parametrize("block", [BASE, 1000, 65536])
def test_levels_match_reference_and_last_partial_bucket(signals, block):
    src, data = signals["noise"]
    pyr = build_pyramid(src, block_frames=block)
    assert pyr.frames == len(data) and pyr.channels == 2
    for level, (mins, maxs, sumsq) in enumerate(pyr.levels):
        size = pyr.level_size(level)
        nb = -(-len(data) // size)
        assert len(mins) == nb
        for j in (0, nb // 2, nb - 1):  # the last bucket is partial
            seg = data[j * size : (j + 1) * size]
            assert mins[j] == seg.min() and maxs[j] == seg.max()
            assert sumsq[j] == pytest.approx(np.sum(seg.astype(np.float64) ** 2), rel=1e-6)
    assert len(pyr.levels[-1][0]) == 1
    assert pyr.levels[-1][0][0] == data.min() and pyr.levels[-1][1][0] == data.max()


@pytest.mark.parametrize("name", ["noise", "sine", "tiny"])
def test_columns_exact_at_every_zoom(signals, name):
    src, data = signals[name]
    pyr = build_pyramid(src, block_frames=4096)
    frames = len(data)
    views = [
        (0, frames, 200),  # whole file
        (0, frames, 1),
        (0, frames, 7),
        (1234, 1234 + 48000, 200),  # about a second: fewer than BASE frames a column
        (frames - 1000, frames, 33),  # the end
        (-5000, frames + 9999, 120),  # reaching outside the sound
        (17, 17 + BASE * 200 + 3, 200),  # just over a bucket a column
        (5, 205, 400),  # narrower than a frame a column
        (frames - 1, frames, 3),
    ]
    for start, end, n in views:
        check(pyr, data, start, end, n)


def test_spike_visible_at_every_zoom(signals):
    src, data = signals["sine"]
    pyr = build_pyramid(src)
    for span in (300_001, 100_000, 20_000, 2_000, 300):
        start = max(0, 123_457 - span // 3)
        _, maxs, _ = pyr.columns(start, start + span, 80)
        assert maxs.max() == pytest.approx(32767 / 32768)
        mins, _, _ = pyr.columns(max(0, 200_003 - span // 2), 200_003 + span // 2, 80)
        assert mins.min() == -1.0


@settings(max_examples=60, deadline=None)
@given(
    start=st.integers(-3000, 560_000),
    length=st.integers(1, 600_000),
    n=st.integers(1, 300),
)
def test_columns_random_queries(signals, start, length, n):
    src, data = signals["noise"]
    pyr = _cached_pyr(src)
    check(pyr, data, start, start + length, n)


_PYRS: dict = {}


def _cached_pyr(src):
    if src.path not in _PYRS:
        _PYRS[src.path] = build_pyramid(src)
    return _PYRS[src.path]


def test_without_reader_close_in_views_use_base_buckets(signals):
    src, data = signals["noise"]
    full = build_pyramid(src)
    bare = Pyramid(full.rate, full.channels, full.frames, full.levels, reader=None)
    mins, maxs, _ = bare.columns(1000, 1000 + 2000, 100)
    bucket = (1000 + np.arange(100) * 20) // BASE
    for i in (0, 50, 99):
        seg = data[bucket[i] * BASE : (bucket[i] + 1) * BASE]
        assert mins[i] == seg.min() / 32768 and maxs[i] == seg.max() / 32768


def test_progress_and_cancel(signals):
    src, _ = signals["noise"]
    seen = []
    build_pyramid(src, progress=seen.append, block_frames=BASE * 16)
    assert seen[-1] == 1.0 and len(seen) > 10
    assert all(0 <= a <= b <= 1 for a, b in zip(seen, seen[1:], strict=False))
    cancel = threading.Event()

    def stop_halfway(fraction):
        if fraction > 0.5:
            cancel.set()

    with pytest.raises(Cancelled):
        build_pyramid(src, progress=stop_halfway, cancel=cancel, block_frames=BASE * 16)


def test_bad_queries_raise_value_error(signals):
    pyr = _cached_pyr(signals["noise"][0])
    with pytest.raises(ValueError):
        pyr.columns(10, 10, 5)
    with pytest.raises(ValueError):
        pyr.columns(0, 100, 0)


def test_truncated_file_builds_from_the_data_there(tmp_path):
    rng = np.random.default_rng(5)
    data = rng.integers(-30000, 30000, size=(50_000, 1), dtype=np.int16)
    path = write_wav(tmp_path / "full.wav", data)
    cut = tmp_path / "cut.wav"
    cut.write_bytes(path.read_bytes()[: 44 + 2 * 30_001])
    pyr = build_pyramid(open_sound(cut))
    assert pyr.frames <= 30_001
    check(pyr, data[: pyr.frames], 0, pyr.frames, 50)


def test_growing_bucket_arrays(signals, monkeypatch):
    monkeypatch.setattr(peaks_build, "INITIAL_BUCKETS", 3)
    src, data = signals["noise"]
    pyr = build_pyramid(src, block_frames=BASE * 5)
    check(pyr, data, 0, len(data), 77)
    check(pyr, data, 999, 999 + 20_000, 200)


def test_flac_that_claims_more_than_it_holds(tmp_path):
    """A FLAC header may claim far more samples than the file holds."""
    rng = np.random.default_rng(9)
    data = rng.integers(-20000, 20000, size=(30_000, 1), dtype=np.int16)
    path = tmp_path / "liar.flac"
    import soundfile as sf

    sf.write(str(path), data, 48000)
    b = bytearray(path.read_bytes())
    v = int.from_bytes(b[18:26], "big") | (48000 * 3600 * 20)  # ~20 hours of samples
    b[18:26] = v.to_bytes(8, "big")
    path.write_bytes(bytes(b))
    src = open_sound(path)
    assert src.frames > 48000 * 3600
    pyr = build_pyramid(src)
    # libsndfile fails on the piece that runs past the real data: the pyramid
    # holds every whole piece before it and says where the data stopped
    assert len(data) - BASE * 16 < pyr.frames <= len(data)
    assert f"the data stops at sample {pyr.frames}" in pyr.problem
    check(pyr, data[: pyr.frames], 0, pyr.frames, 50)
    got = src.read(0, None, dtype="int16")  # the editor reads the whole sound to play it
    assert len(data) - 16384 < len(got) <= len(data)
    np.testing.assert_array_equal(got, data[: len(got)])


# -- the cache ---------------------------------------------------------------


def test_cache_second_open_does_not_rebuild(tmp_path, noise_wav, monkeypatch):
    path, data = noise_wav
    cache = tmp_path / "cache"
    first = peaks_cache.load_or_build_pyramid(path, cache_dir=cache)
    files = list(cache.glob("*.npz"))
    assert len(files) == 1

    def no_build(*a, **k):
        raise AssertionError("rebuilt despite a fresh cache")

    monkeypatch.setattr(peaks_cache, "build_pyramid", no_build)
    again = peaks_cache.load_or_build_pyramid(path, cache_dir=cache)
    for (a1, b1, c1), (a2, b2, c2) in zip(first.levels, again.levels, strict=True):
        np.testing.assert_array_equal(a1, a2)
        np.testing.assert_array_equal(b1, b2)
        np.testing.assert_array_equal(c1, c2)
    # close-in views still read the sound through the cached pyramid
    check(again, data, 100, 2100, 50)


def test_cache_is_stale_after_the_file_changes(tmp_path, noise_wav, monkeypatch):
    path, data = noise_wav
    cache = tmp_path / "cache"
    peaks_cache.load_or_build_pyramid(path, cache_dir=cache)
    louder = np.clip(data.astype(np.int32) * 2, -32768, 32767).astype(np.int16)[:5000]
    write_wav(path, louder)
    pyr = peaks_cache.load_or_build_pyramid(path, cache_dir=cache)
    assert pyr.frames == 5000
    check(pyr, louder, 0, 5000, 10)


def test_corrupt_cache_is_rebuilt(tmp_path, noise_wav):
    path, data = noise_wav
    cache = tmp_path / "cache"
    cache.mkdir()
    (cache / peaks_cache.cache_key(path)).write_bytes(b"PK\x03\x04 not really a zip")
    pyr = peaks_cache.load_or_build_pyramid(path, cache_dir=cache)
    check(pyr, data, 0, len(data), 64)
    assert peaks_cache.load_pyramid(cache / peaks_cache.cache_key(path)) is not None


def test_unwritable_cache_folder_still_builds(tmp_path, noise_wav):
    path, data = noise_wav
    blocker = tmp_path / "file-not-folder"
    blocker.write_text("x")
    pyr = peaks_cache.load_or_build_pyramid(path, cache_dir=blocker / "sub")
    check(pyr, data, 0, len(data), 64)


def test_default_cache_dir_is_the_user_cache(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert peaks_cache.default_cache_dir() == tmp_path / "soundsync-tui" / "peaks"


def test_level_count(signals):
    src, data = signals["noise"]
    assert peaks_build.level_count(len(data)) == len(_cached_pyr(src).levels)


def test_the_cache_is_written_by_the_one_atomic_writer(tmp_path, noise_wav, monkeypatch):
    """The pyramid cache goes through model/save.py's atomic_write (temporary,
    fsync, rename, folder fsync), not a writer of its own."""
    import importlib

    model_save = importlib.import_module("soundsync_tui.model.save")
    written = []
    real = model_save.atomic_write

    def spy(path, data, **kw):
        written.append((str(path), len(data)))
        return real(path, data, **kw)

    monkeypatch.setattr(peaks_cache, "atomic_write", spy)
    cache = tmp_path / "cache"
    path = noise_wav[0]
    peaks_cache.load_or_build_pyramid(path, cache_dir=cache)
    files = list(cache.glob("*.npz"))
    assert [p for p, _ in written] == [str(f) for f in files] and len(files) == 1
    assert not [p for p in cache.iterdir() if p.suffix == ".tmp"]
