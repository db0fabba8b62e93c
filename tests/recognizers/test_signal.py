import numpy as np
import pytest

from soundsync_tui.recognizers.base import RecognizerError
from soundsync_tui.recognizers.signal import as_mono, frame_rms, resample


def test_int16_stereo_is_mixed_and_scaled():
    x = np.array([[32767, -32768], [16384, 16384], [0, -16384]], dtype=np.int16)
    mono = as_mono(x)
    assert mono.dtype == np.float32
    assert mono == pytest.approx([(32767 - 32768) / 65536, 0.5, -0.25], abs=1e-4)


def test_float_multichannel_and_nan_are_handled():
    x = np.zeros((10, 6), np.float32)
    x[:, 2] = 0.6
    x[3, 0] = np.nan
    mono = as_mono(x)
    assert mono[0] == pytest.approx(0.1)
    assert np.isfinite(mono).all()


@pytest.mark.parametrize("bad", [np.zeros((2, 2, 2)), np.zeros((5, 0)), np.array(["a", "b"])])
def test_unusable_arrays_are_refused_clearly(bad):
    with pytest.raises(RecognizerError):
        as_mono(bad)


@pytest.mark.parametrize("rate", [8000, 11025, 22050, 44100, 48000, 96000, 22051])
def test_resampling_keeps_pitch_and_length(rate):
    t = np.arange(rate) / rate
    x = np.sin(2 * np.pi * 440 * t).astype(np.float32)
    y = resample(x, rate, 16000)
    assert abs(len(y) - 16000) <= 16
    spectrum = np.abs(np.fft.rfft(y[: 16000 - 16]))
    peak = np.argmax(spectrum) * 16000 / (16000 - 16)
    assert peak == pytest.approx(440, abs=3)


def test_frame_rms_follows_the_frames():
    rate, fps = 1000, 10
    x = np.zeros(rate, np.float32)
    x[300:400] = 0.5  # frame 3
    rms = frame_rms(x, rate, fps)
    assert len(rms) == 10
    assert rms[3] == pytest.approx(0.5)
    assert rms[[0, 1, 2, 4, 9]].max() == 0


def test_cut_points_fall_in_pauses():
    from soundsync_tui.recognizers.pieces import cut_points

    rate = 1000
    x = np.full(30 * rate, 0.5, np.float32)
    for pause in (7.0, 15.0, 22.0):  # quiet stretches of 0.3 s
        x[int(pause * rate) : int((pause + 0.3) * rate)] = 0.0
    cuts = cut_points(x, rate, longest=10.0)
    assert len(cuts) == 4
    for (_, b), pause in zip(cuts, (7.0, 15.0, 22.0), strict=False):
        assert pause < b / rate < pause + 0.3
    assert cut_points(x[: 5 * rate], rate, longest=10.0) == [(0, 5 * rate)]
    # no pause: cut at the quietest point of the second half
    y = np.full(25 * rate, 0.5, np.float32)
    y[8 * rate] = 0.0
    assert cut_points(y, rate, longest=10.0)[0] == (0, 8 * rate)


@pytest.mark.parametrize("rate", [8000, 11025, 22050, 24000, 32000, 44100, 48000, 96000, 22051])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("n", [1, 7, 4410, 30001])
def test_resampling_is_scipy_resample_poly_to_the_bit(rate, dtype, n):
    """The numpy resampler (no scipy.signal import at start-up) gives the samples
    scipy's resample_poly gave, so the tracks stay the same byte for byte."""
    from math import gcd

    from scipy.signal import resample_poly

    x = np.random.default_rng(n).normal(0.0, 0.2, n).astype(dtype)
    g = gcd(rate, 16000)
    up, down = 16000 // g, rate // g
    if up > 4096 or down > 4096:
        up, down = round(16000 / rate * 1000), 1000
        g = gcd(up, down)
        up, down = up // g, down // g
    expected = resample_poly(x, up, down).astype(np.float32)
    got = resample(x, rate, 16000)
    assert got.dtype == np.float32
    assert got.shape == expected.shape
    assert np.array_equal(got, expected)


def test_the_recognizers_do_not_import_scipy_signal():
    import subprocess
    import sys

    code = (
        "import sys; import soundsync_tui.recognizers.phoneme, soundsync_tui.recognizers.dialog;"
        "print('scipy.signal' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
