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
