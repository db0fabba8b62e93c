"""What a file is, by its content: the one file-kind rule of the project.

The editor (what it opens), the command line (what ``info`` and ``check``
read), the file picker (what each entry says it is) and the project search
for keysets all ask :func:`sniff_path` (or :func:`sniff_bytes` for bytes in
hand).  Only the first :data:`HEAD_BYTES` bytes are read.  The answer is one
of four kinds, with a one-line reason:

``"sound"``
    The header of a format libsndfile reads (the magic numbers of
    :data:`SOUND_FORMATS`; an MP3 by its ID3 tag or an MPEG audio frame
    header; and, as libsndfile does by the name, a file named ``.mp3``
    whose head holds two MPEG frames one after the other, whatever comes
    before them).  Headerless formats (raw PCM, HTK, Akai MPC 2000, SD2
    resource forks) have no magic number and are not recognised.
``"keyset"``
    Text whose first statement is ``wire`` or that begins a ``keyset`` or
    ``shapeset`` block (:func:`looks_like_keyset`).
``"track"``
    Any other text, an empty file included: the model reads it and reports
    what is wrong, line by line.  Text here means UTF-8 (a byte order mark
    allowed) or nearly so: a few bytes that are not UTF-8 (a Latin-1 name)
    or control characters still make a text file, which the model reports.
``"other"``
    Neither: text in UTF-16 or UTF-32 (a track saved by an editor in the
    wrong encoding: the reason says to save it as UTF-8), other binary
    bytes, a folder or a special file.  The editor refuses these instead of
    making a new track beside them.
"""

from __future__ import annotations

import os
import re
import stat
from typing import NamedTuple

HEAD_BYTES = 4096
TRACK, KEYSET, SOUND, OTHER = "track", "keyset", "sound", "other"
NOT_OURS = "not a track, keyset or sound file"

# (magic at offset 0, magic at offset 8 or None, format name).  From
# libsndfile's guess_file_type (sndfile.c); the MPEG frame header, ID3, IRCAM
# and MIDI sample dump are tested in _sound_format.
SOUND_FORMATS = (
    (b"RIFF", b"WAVE", "WAVE"),
    (b"RIFX", b"WAVE", "WAVE"),
    (b"RF64", b"WAVE", "RF64"),
    (b"BW64", b"WAVE", "RF64"),
    (b"riff\x2e\x91\xcf\x11\xa5\xd6\x28\xdb", None, "Wave64"),
    (b"FORM", b"AIFF", "AIFF"),
    (b"FORM", b"AIFC", "AIFF-C"),
    (b"FORM", b"8SVX", "Amiga 8SVX"),
    (b"FORM", b"16SV", "Amiga 16SV"),
    (b".snd", None, "Sun/NeXT au"),
    (b"dns.", None, "Sun/NeXT au"),
    (b"caff", b"desc", "CAF"),
    (b"fLaC", None, "FLAC"),
    (b"OggS", None, "Ogg"),
    (b"NIST_1A", None, "NIST SPHERE"),
    (b"Creative Voice File", None, "VOC"),
    (b" paf", None, "Ensoniq PARIS"),
    (b"fap ", None, "Ensoniq PARIS"),
    (b"PVF1", None, "PVF"),
    (b"Extended Instrument: ", None, "FastTracker XI"),
    (b"MATLAB 5", None, "MAT5"),
    (b"\x00\x00\x03\xe8\x00\x00\x00\x01\x00\x00\x00\x01", None, "MAT4"),
    (b"\x00\x00\x00\x00\x01\x00\x00\x00\x01\x00\x00\x00", None, "MAT4"),
    (b"2BIT", None, "AVR"),
    (b"ALawSoundFile", None, "Psion WVE"),
    (b"DiamondWare ", None, "DiamondWare"),
    (b"LM89", None, "Yamaha TX16W"),
    (b"53\x00\x00", None, "Yamaha TX16W"),
)
# what a narrow column (the file picker's) says for text in these encodings
_SHORT = {"UTF-16": "UTF-16 text", "UTF-32": "UTF-32 text"}


class Sniffed(NamedTuple):
    """What a file is: ``kind`` (``"track"``, ``"keyset"``, ``"sound"`` or
    ``"other"``) and ``reason``, a phrase that follows ``"FILE: "`` in a
    one-line message (``"a sound file (WAVE)"``, ``"UTF-16 text; save it as
    UTF-8"``, ``"not a track, keyset or sound file"``).  ``short`` is a word
    or two for a narrow column (``"keyset"``, ``"UTF-16 text"``,
    ``"binary"``)."""

    kind: str
    reason: str
    short: str


_TRACK = Sniffed(TRACK, "a track file", TRACK)
_KEYSET = Sniffed(KEYSET, "a keyset file", KEYSET)
_BINARY = Sniffed(OTHER, NOT_OURS, "binary")


def sniff_path(path) -> Sniffed:
    """What the file at ``path`` is, from its first :data:`HEAD_BYTES` bytes.

    A folder or a special file (a fifo, a device) is ``"other"`` and is not
    read, so this never blocks.

    Raises
    ------
    OSError
        When the file cannot be opened or read (missing, no permission).
    """
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    try:
        mode = os.fstat(fd).st_mode
        if stat.S_ISDIR(mode):
            return Sniffed(OTHER, "is a folder, not a file", "folder")
        if not stat.S_ISREG(mode):
            return Sniffed(OTHER, "not a regular file", "not a file")
        chunks, size = [], 0
        while size < HEAD_BYTES:
            chunk = os.read(fd, HEAD_BYTES - size)
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    finally:
        os.close(fd)
    return sniff_bytes(b"".join(chunks), os.fspath(path))


def sniff_bytes(data: bytes, name: str = "") -> Sniffed:
    """What a file whose content starts with ``data`` is (only the first
    :data:`HEAD_BYTES` bytes are looked at).

    ``name``, the file's name, counts in one case only, as it does for
    libsndfile: an MP3 with something before its first frame (padding, a
    broken tag) is read when it is named ``.mp3``, so bytes that are not
    text, in a file so named, whose head holds two MPEG audio frames one
    after the other, are a sound.
    """
    head = data[:HEAD_BYTES]
    # a byte order mark first: FF FE is also the start of an MPEG frame header
    wide = _wide_text(head, bom=True)
    fmt = None if wide else sound_format(head)
    if fmt is not None:
        return Sniffed(SOUND, f"a sound file ({fmt})", SOUND)
    wide = wide or _wide_text(head, bom=False)
    if wide:
        return Sniffed(OTHER, f"{wide} text; save it as UTF-8", _SHORT[wide])
    if not _is_text(head):
        if name.lower().endswith(".mp3") and _mpeg_frames(head):
            return Sniffed(SOUND, "a sound file (MP3)", SOUND)
        return _BINARY
    return _KEYSET if looks_like_keyset(head) else _TRACK


def sound_format(head: bytes) -> str | None:
    """The name of the sound format whose header ``head`` starts with, or None."""
    for magic, at8, name in SOUND_FORMATS:
        if head.startswith(magic) and (at8 is None or head[8:12] == at8):
            return name
    if len(head) < 4:
        return None
    b0, b1, b2, b3 = head[:4]
    if head.startswith(b"ID3") and b3 in (2, 3, 4):
        return "MP3"
    # MPEG audio frame header: 11 sync bits, a version, a layer, a bit rate
    # and a sample rate that are not the reserved values
    if (
        b0 == 0xFF
        and b1 & 0xE0 == 0xE0
        and (b1 >> 3) & 3 != 1
        and (b1 >> 1) & 3 != 0
        and b2 >> 4 != 15
        and (b2 >> 2) & 3 != 3
    ):
        return "MP3"
    if (b0, b1, b3) == (0x64, 0xA3, 0) and b2 & 0xF8 == 0:
        return "IRCAM"
    if (b0, b2, b3) == (0, 0xA3, 0x64) and b1 & 0xF8 == 0:
        return "IRCAM"
    if b0 == 0xF0 and b1 == 0x7E and b3 == 0x01 and b2 & 0x80 == 0:
        return "MIDI sample dump"
    return None


# MPEG audio bit rates in kbit/s by [MPEG-1?][layer 1, 2, 3][index 1..14]
_KBITS = {
    (True, 1): (32, 64, 96, 128, 160, 192, 224, 256, 288, 320, 352, 384, 416, 448),
    (True, 2): (32, 48, 56, 64, 80, 96, 112, 128, 160, 192, 224, 256, 320, 384),
    (True, 3): (32, 40, 48, 56, 64, 80, 96, 112, 128, 160, 192, 224, 256, 320),
    (False, 1): (32, 48, 56, 64, 80, 96, 112, 128, 144, 160, 176, 192, 224, 256),
    (False, 2): (8, 16, 24, 32, 40, 48, 56, 64, 80, 96, 112, 128, 144, 160),
    (False, 3): (8, 16, 24, 32, 40, 48, 56, 64, 80, 96, 112, 128, 144, 160),
}
_RATES = {3: (44100, 48000, 32000), 2: (22050, 24000, 16000), 0: (11025, 12000, 8000)}


def _frame_length(head: bytes, i: int) -> int:
    """The length of the MPEG audio frame whose header starts at ``i``, or 0
    when no valid header (with a bit rate, not free format) starts there."""
    if i + 4 > len(head) or head[i] != 0xFF:
        return 0
    b1, b2 = head[i + 1], head[i + 2]
    version, layer = (b1 >> 3) & 3, 4 - ((b1 >> 1) & 3)
    index, rate = b2 >> 4, (b2 >> 2) & 3
    if b1 & 0xE0 != 0xE0 or version == 1 or layer == 4 or index in (0, 15) or rate == 3:
        return 0
    mpeg1 = version == 3
    bits = _KBITS[mpeg1, layer][index - 1] * 1000
    rate_hz = _RATES[version][rate]
    pad = (b2 >> 1) & 1
    if layer == 1:
        return (12 * bits // rate_hz + pad) * 4
    per = 72 if layer == 3 and not mpeg1 else 144
    return per * bits // rate_hz + pad


def _mpeg_frames(head: bytes) -> bool:
    """Whether ``head`` holds an MPEG audio frame header followed right after
    its frame by another (the way decoders find the first frame)."""
    i = head.find(b"\xff")
    while 0 <= i:
        n = _frame_length(head, i)
        if n and _frame_length(head, i + n):
            return True
        i = head.find(b"\xff", i + 1)
    return False


def _ascii_share(text: str) -> float:
    """The share of ``text`` that is printable ASCII, tab or line break."""
    if not text:
        return 0.0
    plain = sum(1 for c in text if " " <= c <= "~" or c in "\t\r\n")
    return plain / len(text)


def _wide_text(head: bytes, bom: bool) -> str | None:
    """``"UTF-16"`` or ``"UTF-32"`` when ``head`` is text in that encoding
    with a byte order mark (``bom``), or UTF-16 without one (not ``bom``),
    else None.  Track and keyset files are mostly ASCII words and numbers,
    so at least half the characters must be printable ASCII."""
    candidates = []
    if not bom:
        if b"\x00" not in head or len(head) < 4:
            return None
        odd, even = head[1::2], head[0::2]
        if odd.count(0) >= 0.9 * len(odd):
            candidates.append(("UTF-16", "utf-16-le", 2))
        elif even.count(0) >= 0.9 * len(even):
            candidates.append(("UTF-16", "utf-16-be", 2))
    elif head.startswith((b"\xff\xfe\x00\x00", b"\x00\x00\xfe\xff")):
        candidates.append(("UTF-32", "utf-32", 4))
    elif head.startswith((b"\xff\xfe", b"\xfe\xff")):
        candidates.append(("UTF-16", "utf-16", 2))
    for name, codec, width in candidates:
        cut = len(head) - len(head) % width
        text = head[:cut].decode(codec, "replace").lstrip("\ufeff")
        if _ascii_share(text) >= 0.5:
            return name
    return None


_CONTROL = re.compile(rb"[\x00-\x08\x0e-\x1a\x1c-\x1f\x7f]")
_NOT_UTF8 = re.compile("[\udc80-\udcff]")  # bytes kept by surrogateescape


def _is_text(head: bytes) -> bool:
    """Whether ``head`` reads as (nearly) UTF-8 text: no NUL, and at most a
    tenth of its characters bytes that are not UTF-8 or control characters
    other than tab, line breaks, form feed and escape (the model reads and
    reports those)."""
    if b"\x00" in head:
        return False
    if head.isascii():
        bad = len(_CONTROL.findall(head))
        return bad * 10 <= len(head)
    text = head.decode("utf-8", "surrogateescape")
    bad = len(_NOT_UTF8.findall(text)) + len(_CONTROL.findall(head))
    return bad * 10 <= len(text)


_BLANKS = re.compile(rb"[ \t]+")
_KEYSET_BLOCKS = (b"keyset", b"shapeset")


def looks_like_keyset(data: bytes) -> bool:
    """Whether the start of a file reads as a keyset file (else a track).

    Only the first :data:`HEAD_BYTES` bytes are looked at (a line cut there is
    left out, so the whole file and its first 4 KB read the same way). A keyset
    file's first statement is ``wire``, or one of its lines begins a ``keyset``
    or ``shapeset`` block. Lines are read as the model reads them
    (FORMAT-NOTES §1, §3): tokens split by spaces or tabs, LF or CRLF, a UTF-8
    byte order mark before the first line, and a line whose first token starts
    with ``#`` a comment (the format has no comments after tokens), so
    ``# begin keyset mouth`` in a track's comment does not make it a keyset.
    """
    head = data[:HEAD_BYTES]
    if len(head) == HEAD_BYTES and not head.endswith(b"\n"):
        head = head[: head.rfind(b"\n") + 1]
    if b"begin" not in head and b"wire" not in head:
        return False
    if head.startswith(b"\xef\xbb\xbf"):
        head = head[3:]
    first = True
    for line in head.split(b"\n"):
        tokens = _BLANKS.split(line.removesuffix(b"\r").strip(b" \t"), 2)
        word = tokens[0]
        if not word or word.startswith(b"#"):
            continue
        if first and word == b"wire":
            return True
        first = False
        if word == b"begin" and len(tokens) > 1 and tokens[1] in _KEYSET_BLOCKS:
            return True
    return False
