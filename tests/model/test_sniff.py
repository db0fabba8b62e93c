"""The one file-kind rule (``model.sniff``): sounds by the magic numbers of the
formats libsndfile reads, UTF-16/UTF-32 text named as such, other bytes
"other", and any UTF-8 (or nearly) text a keyset or a track."""

from __future__ import annotations

import io
import os
import random
from pathlib import Path

import numpy as np
import pytest
import soundfile

from soundsync_tui.model.sniff import (
    HEAD_BYTES,
    NOT_OURS,
    SOUND_FORMATS,
    sniff_bytes,
    sniff_path,
    sound_format,
)

DEMO = Path(__file__).resolve().parents[2] / "soundsync_tui" / "demo" / "frog"
TRACK = (
    "# the frog\nfps 24\nsound frog.wav\n\nbegin keytrack head\n    event 0 open flat 1.0\nend\n"
)
KEYSET = "wire w 0\n\nbegin keyset head\n    key open 0 open.png\nend\n"
# formats without a magic number: libsndfile itself goes by the name or by
# the file's length for these
HEADERLESS = {"RAW", "HTK", "MPC2K", "SD2"}


def test_the_demo_files():
    assert sniff_path(DEMO / "sound" / "frog.wav") == ("sound", "a sound file (WAVE)", "sound")
    assert sniff_path(DEMO / "frog.track").kind == "track"
    assert sniff_path(DEMO / "frog.keyset").kind == "keyset"
    assert sniff_path(DEMO / "sound" / "README.txt").kind == "track"  # text is a track
    pix = sniff_path(DEMO / "pix" / "frog.0")
    assert (pix.kind, pix.reason) == ("other", NOT_OURS)


def _written(fmt: str) -> bytes | None:
    data = np.zeros((2000, 1), dtype="float32")
    rate = 8000 if fmt in ("WVE", "VOC") else 44100
    buf = io.BytesIO()
    try:
        soundfile.write(buf, data, rate, format=fmt)
    except Exception:  # a build without this format's encoder
        return None
    return buf.getvalue()


def test_every_sound_libsndfile_writes_is_a_sound():
    written = {}
    for fmt in sorted(set(soundfile.available_formats()) - HEADERLESS):
        data = _written(fmt)
        if data is not None:
            written[fmt] = sniff_bytes(data)
    assert {"WAV", "AIFF", "FLAC", "OGG", "AU", "CAF", "W64", "RF64"} <= set(written)
    wrong = {fmt: s for fmt, s in written.items() if s.kind != "sound"}
    assert not wrong
    assert written["WAV"].reason == "a sound file (WAVE)"
    assert written["FLAC"].reason == "a sound file (FLAC)"
    assert written["OGG"].reason == "a sound file (Ogg)"


@pytest.mark.parametrize("magic, at8, name", SOUND_FORMATS, ids=[f[2] for f in SOUND_FORMATS])
def test_each_magic_number_alone(magic, at8, name):
    head = magic.ljust(8, b"\x00") + (at8 or b"\x00\x00\x00\x00") + bytes(100)
    assert sound_format(head) == name
    assert sniff_bytes(head).kind == "sound"


@pytest.mark.parametrize(
    "head, name",
    [
        (b"ID3\x03\x00\x00\x00\x00\x00\x00", "MP3"),
        (b"ID3\x04\x00\x00\x00\x00\x00\x00", "MP3"),
        (b"\xff\xfb\x90\xc4" + bytes(64), "MP3"),  # MPEG-1 layer III, 128 kbit/s
        (b"\xff\xf3\x64\xc4" + bytes(64), "MP3"),  # MPEG-2 layer III
        (b"\xff\xfd\x90\x00" + bytes(64), "MP3"),  # MPEG-1 layer II
        (b"d\xa3\x02\x00" + bytes(64), "IRCAM"),
        (b"\x00\x02\xa3d" + bytes(64), "IRCAM"),
        (b"\xf0\x7e\x00\x01" + bytes(64), "MIDI sample dump"),
    ],
)
def test_headers_tested_by_their_bits(head, name):
    assert sound_format(head) == name


@pytest.mark.parametrize(
    "head",
    [
        b"RIFF\x10\x00\x00\x00AVI LIST",  # a RIFF that is not a WAVE
        b"FORM\x10\x00\x00\x00ILBMBMHD",  # an IFF picture
        b"caff\x00\x01\x00\x00junk",  # no desc chunk
        b"\xff\xe1\x00\x00",  # a reserved MPEG version
        b"\xff\xf1\x50\x80",  # AAC in ADTS (layer bits 00): not read by libsndfile
        b"\xff\xfb\xf0\x00",  # a reserved bit rate
        b"\xff\xfb\x9c\x00",  # a reserved sample rate
        b"ID3\x09",
        b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR",
    ],
)
def test_near_misses_are_not_sounds(head):
    assert sound_format(head) is None
    assert sniff_bytes(head + bytes(64)).kind == "other"


@pytest.mark.parametrize(
    "encoding, name",
    [
        ("utf-16", "UTF-16"),  # with a byte order mark, little-endian here
        ("utf-16-be", "UTF-16"),
        ("utf-16-le", "UTF-16"),
        ("utf-32", "UTF-32"),
    ],
)
@pytest.mark.parametrize("bom", [False, True])
def test_a_track_saved_as_utf16_or_utf32_is_named_so(encoding, name, bom):
    data = (("\ufeff" if bom and encoding != "utf-16" else "") + TRACK).encode(encoding)
    if encoding == "utf-32" and not bom:
        data = TRACK.encode("utf-32")  # UTF-32 is told by its byte order mark only
    found = sniff_bytes(data)
    assert found.kind == "other"
    assert found.reason == f"{name} text; save it as UTF-8"
    assert found.short == f"{name} text"


def test_utf16_little_endian_mark_and_mpeg_sync_are_told_apart():
    # FF FE starts both a UTF-16LE byte order mark and an MPEG layer I frame
    assert sniff_bytes("\ufeff".encode("utf-16-le") + TRACK.encode("utf-16-le")).kind == "other"
    frames = b"\xff\xfe\x90\xc4" + bytes(range(256)) * 4
    assert sniff_bytes(frames) == ("sound", "a sound file (MP3)", "sound")


@pytest.mark.parametrize("size", [16, 100, 512, HEAD_BYTES, 3 * HEAD_BYTES])
def test_random_bytes_are_other(size):
    rng = random.Random(size)
    for _ in range(50):
        data = bytes(rng.randrange(256) for _ in range(size))
        found = sniff_bytes(data)
        if sound_format(data) is not None:  # a random MPEG sync (rare): a sound
            continue
        assert (found.kind, found.reason, found.short) == ("other", NOT_OURS, "binary"), data[:16]


@pytest.mark.parametrize(
    "data, kind",
    [
        (b"", "track"),
        (b"\n\n", "track"),
        (TRACK.encode(), "track"),
        (TRACK.replace("\n", "\r\n").encode(), "track"),
        (b"\xef\xbb\xbf" + TRACK.encode(), "track"),
        (KEYSET.encode(), "keyset"),
        # a few bytes that are not UTF-8 (a Latin-1 name) leave a track a track
        ("fps 24\nsound grenouille-\xe9t\xe9.wav\nmark 1 \xe9\n".encode("latin-1"), "track"),
        # so do control characters: the model reports them with their place
        (b"fps 24\nsound \x1b]2;PWNED\x07.aiff\n" + b"mark 3 a\n" * 5, "track"),
        (("mark 1 \u00e9\n" * 400).encode(), "track"),  # UTF-8 through and through
    ],
)
def test_text_is_a_track_or_a_keyset(data, kind):
    assert sniff_bytes(data).kind == kind


def test_a_character_cut_at_the_end_of_the_head_is_still_text():
    # 11 bytes a line after a 7-byte comment: the head ends inside a euro sign
    data = ("# frog\n" + "mark 1 \u20ac\n" * 1000).encode()
    with pytest.raises(UnicodeDecodeError):
        data[:HEAD_BYTES].decode()
    assert sniff_bytes(data).kind == "track"


def test_only_the_head_counts(tmp_path):
    path = tmp_path / "long.track"
    path.write_bytes(TRACK.encode() + b"#" * HEAD_BYTES + b"\x00\x01\x02")
    assert sniff_path(path).kind == "track"
    assert sniff_bytes(b"\x00" * 3 + TRACK.encode()).kind == "other"


def test_folders_fifos_and_missing_files(tmp_path):
    assert sniff_path(tmp_path) == ("other", "is a folder, not a file", "folder")
    fifo = tmp_path / "pipe.track"
    os.mkfifo(fifo)  # opened without blocking, and not read
    assert sniff_path(fifo) == ("other", "not a regular file", "not a file")
    with pytest.raises(FileNotFoundError):
        sniff_path(tmp_path / "gone.track")


def test_the_project_search_for_keysets_goes_by_content(tmp_path):
    """A keyset named ``.track`` is found; a ``.ks`` that holds a track, a sound
    and binary bytes are not candidates (the names once decided this)."""
    from soundsync_tui.model.project import Project
    from soundsync_tui.model.track import load_track
    from soundsync_tui.model.validate import find_keyset_for

    (tmp_path / "a.track").write_text(TRACK)
    (tmp_path / "shapes.track").write_text(KEYSET)
    (tmp_path / "old.ks").write_text(TRACK)
    (tmp_path / "z.keyset").write_bytes(TRACK.encode("utf-16"))
    (tmp_path / "frog.wav").write_bytes((DEMO / "sound" / "frog.wav").read_bytes())
    (tmp_path / "noise").write_bytes(bytes(range(256)))
    (tmp_path / "more.keyset").write_text(KEYSET.replace("head", "brow"))
    project = Project(tmp_path)
    track = load_track(tmp_path / "a.track")
    assert project.keyset_candidates(tmp_path / "a.track") == [
        tmp_path / "more.keyset",  # the keyset names first
        tmp_path / "shapes.track",
    ]
    found = find_keyset_for(track, project)
    assert found is not None and found.path == str(tmp_path / "shapes.track")


# MPEG-1 layer III frames at 128 kbit/s and 44.1 kHz: 417 bytes each
FRAMES = (b"\xff\xfb\x90\xc4" + bytes(413)) * 4


@pytest.mark.parametrize("before", [bytes(100), b"junk" * 10, bytes(3000)])
def test_an_mp3_with_something_before_its_first_frame(tmp_path, before):
    """libsndfile reads it when it is named .mp3 (by its name), so the sniffer
    does too, when two frames follow each other; under another name it is
    binary bytes."""
    data = before + FRAMES
    assert sniff_bytes(data, "song.mp3") == ("sound", "a sound file (MP3)", "sound")
    assert sniff_bytes(data, "song.MP3").kind == "sound"
    assert sniff_bytes(data, "song.track").kind == "other"
    assert sniff_bytes(data).kind == "other"
    (tmp_path / "song.mp3").write_bytes(data)
    assert sniff_path(tmp_path / "song.mp3").kind == "sound"
    # one frame header alone, or frames that do not follow each other, are not enough
    lone = before + b"\xff\xfb\x90\xc4" + bytes(1000)
    assert sniff_bytes(lone, "song.mp3").kind == "other"


def test_random_bytes_named_mp3_are_other():
    rng = random.Random(3)
    for _ in range(100):
        data = bytes(rng.randrange(256) for _ in range(HEAD_BYTES))
        assert sniff_bytes(data, "noise.mp3").kind == "other"
