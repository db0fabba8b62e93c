"""open_sound: every format libsndfile reads; hostile files refused with a clear message."""

from __future__ import annotations

import struct

import numpy as np
import pytest
import soundfile as sf

from soundsync_tui.audio.source import MAX_CHANNELS, SoundError, open_sound


@pytest.mark.parametrize(
    "ext,fmt,subtype",
    [
        ("wav", "WAV", "PCM_16"),
        ("wav", "WAV", "PCM_24"),
        ("wav", "WAV", "FLOAT"),
        ("aiff", "AIFF", "PCM_16"),
        ("flac", "FLAC", "PCM_16"),
        ("ogg", "OGG", "VORBIS"),
        ("mp3", "MP3", "MPEG_LAYER_III"),
    ],
)
def test_formats_open_with_their_length_and_samples(tmp_path, ext, fmt, subtype):
    if fmt not in sf.available_formats():
        pytest.fail(f"the installed libsndfile cannot write {fmt}")
    rate = 22050
    t = np.arange(rate) / rate
    tone = (0.5 * np.sin(2 * np.pi * 440 * t)).astype(np.float32)
    path = tmp_path / f"tone.{ext}"
    sf.write(str(path), tone, rate, format=fmt, subtype=subtype)
    with open_sound(path) as src:
        assert src.rate == rate and src.channels == 1
        lossy = fmt in ("OGG", "MP3")
        # lossy codecs pad the start/end a little
        assert abs(src.frames - rate) <= (2000 if lossy else 0)
        assert src.seconds == pytest.approx(src.frames / rate)
        assert src.frames_at(30) == -(-src.frames * 30 // rate)
        f = src.read(0, src.frames)
        assert f.dtype == np.float32 and f.shape == (src.frames, 1)
        i = src.read(1000, 1100, dtype="int16")
        assert i.dtype == np.int16 and i.shape == (100, 1)
        if not lossy:
            np.testing.assert_allclose(f[:, 0], tone, atol=1e-4)
            np.testing.assert_allclose(i[:, 0] / 32767.0, tone[1000:1100], atol=2e-4)
        else:
            # the decoded tone still carries the tone's energy
            assert 0.3 < float(np.sqrt(np.mean(f**2))) < 0.4


def test_float_file_beyond_full_scale_clips_as_int16(tmp_path):
    path = tmp_path / "loud.wav"
    sf.write(str(path), np.array([0.0, 1.5, -2.0, 0.5], np.float32), 8000, subtype="FLOAT")
    with open_sound(path) as src:
        assert src.read(0, 4, dtype="int16")[:, 0].tolist() == [0, 32767, -32768, 16384]


def test_read_clips_range_and_reads_stereo(noise_wav):
    path, data = noise_wav
    with open_sound(path) as src:
        assert (src.rate, src.channels, src.frames) == (48000, 2, len(data))
        np.testing.assert_array_equal(src.read(-10, 5, dtype="int16"), data[:5])
        np.testing.assert_array_equal(src.read(len(data) - 3, None, dtype="int16"), data[-3:])
        assert src.read(len(data) + 5, len(data) + 9).shape == (0, 2)
        with pytest.raises(ValueError):
            src.read(0, 10, dtype="int32")


def _wav_bytes(channels=2, rate=48000, frames=100):
    data = np.zeros((frames, channels), np.int16)
    body = data.tobytes()
    hdr = b"RIFF" + struct.pack("<I", 36 + len(body)) + b"WAVEfmt "
    hdr += struct.pack("<IHHIIHH", 16, 1, channels, rate, rate * 2 * channels, 2 * channels, 16)
    return bytearray(hdr + b"data" + struct.pack("<I", len(body)) + body)


def _hostile(tmp_path, name, mutate):
    b = _wav_bytes()
    mutate(b)
    p = tmp_path / name
    p.write_bytes(bytes(b))
    return p


@pytest.mark.parametrize(
    "name,mutate,words",
    [
        ("zero-channels.wav", lambda b: struct.pack_into("<H", b, 22, 0), "channel"),
        ("many.wav", lambda b: struct.pack_into("<HH", b, 22, 64, 128) or None, "64 channels"),
        ("rate0.wav", lambda b: struct.pack_into("<I", b, 24, 0), "not a sound file"),
        ("rate5.wav", lambda b: struct.pack_into("<I", b, 24, 5), "5 Hz"),
        ("nodata.wav", lambda b: b.__delitem__(slice(44, None)), "no samples"),
    ],
)
def test_hostile_headers_are_refused(tmp_path, name, mutate, words):
    p = _hostile(tmp_path, name, mutate)
    with pytest.raises(SoundError) as err:
        open_sound(p)
    assert str(p) in str(err.value)
    assert words in str(err.value)


def test_more_channels_than_the_limit(tmp_path):
    p = tmp_path / "wide.wav"
    sf.write(str(p), np.zeros((10, MAX_CHANNELS + 1), np.int16), 8000)
    with pytest.raises(SoundError, match="33 channels; at most 32"):
        open_sound(p)


def test_text_file_named_wav_and_missing_and_folder(tmp_path):
    t = tmp_path / "notes.wav"
    t.write_text("this is not a sound\x1b[31m\n" * 20)
    with pytest.raises(SoundError, match="not a sound file"):
        open_sound(t)
    with pytest.raises(SoundError, match="no such file"):
        open_sound(tmp_path / "nope.wav")
    with pytest.raises(SoundError, match="folder"):
        open_sound(tmp_path)
    (tmp_path / "empty.wav").write_bytes(b"")
    with pytest.raises(SoundError) as err:
        open_sound(tmp_path / "empty.wav")
    assert "\x1b" not in str(err.value)


def test_absurd_length_is_refused(tmp_path, monkeypatch):
    import soundsync_tui.audio.source as source

    p = tmp_path / "long.wav"
    sf.write(str(p), np.zeros(8000, np.int16), 8000)
    monkeypatch.setattr(source, "MAX_SECONDS", 0.5)
    with pytest.raises(SoundError, match="claims 8000 samples"):
        open_sound(p)


def test_truncated_data_reads_what_is_there(noise_wav, tmp_path):
    path, data = noise_wav
    raw = path.read_bytes()
    cut = tmp_path / "cut.wav"
    cut.write_bytes(raw[: 44 + 4 * 1000 + 3])  # the header still claims 100,003 frames
    with open_sound(cut) as src:
        got = src.read(0, None, dtype="int16")
        assert len(got) <= 1001
        np.testing.assert_array_equal(got[:1000], data[:1000])
