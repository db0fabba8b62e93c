"""Write the seed corpora under ``fuzz/corpus/<target>/`` (small files, kept in
the repository): ``python fuzz/make_corpus.py``.

Text targets (parser, views, edits): the demo's track and keyset, the classic
frog track of the editor's tests, and the broken shapes the model's tests use
(unclosed blocks, stray ``end``, CRLF and stray CRs, a byte order mark, bad
numbers, control characters, invalid UTF-8).  Edits seeds carry four bytes in
front that choose the edits.  Sound: tiny WAV (8-, 16-, 24-bit, float, stereo),
AIFF, FLAC and AU files written by libsndfile.  Image: tiny PNGs (RGB, RGBA,
grey, palette, 16-bit) and Alias PIX files (8 and 24 bits), and two of the
demo's pictures.
"""

from __future__ import annotations

import io
import shutil
import sys
from pathlib import Path

import numpy as np
import soundfile as sf
from PIL import Image

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
DEMO = ROOT / "soundsync_tui" / "demo" / "frog"
sys.path.insert(0, str(ROOT))

BROKEN = {
    "unclosed": "fps 24\n\nbegin keytrack head\n  event 0 closed flat 1.0\n  event 4 open flat 1\n",
    "stray_end": "fps 24\nend\nbegin marktrack\n  mark 2 R\nend marktrack\nend keytrack head\n",
    "inner_block": (
        "fps 24\nbegin keytrack head\n  event 0 closed flat 1.0\n  begin other\n"
        "  event 9 a flat 1\nend keytrack head\n"
    ),
    "crlf": "sound a.wav\r\nfps 24\r\nbegin keytrack a\r\n\tevent 1 x flat 1.0\r\r\nend\r\n",
    "stray_cr": "fps 24\nbegin keytrack a\n\t\r \n\tevent 1 x flat 1\nend\n# a comment\r\t\n",
    "bom": "\ufefffps 25\nbegin marktrack\n\tmark 3 a\n\tmark 1e300 z\nend\n",
    "numbers": (
        "fps 0\nbegin keytrack a\n\tevent 1e15 closed flat 1.0\n\tevent 2 x flat nan\n"
        "\tevent -3 x wobbly 1\n\tevent 5 x flat 1e300\nend\n"
    ),
    "controls": "sound \x1b]2;PWNED\x07.aiff\nfps 24\nbegin marktrack\n\tmark 1 \u202e\nend\n",
    "keyset_broken": "wire w 0\nbegin keyset head\n\tkey open 0\n\tkey\nend keyset foot\n",
    "recognizer": (
        "fps 24\nbegin keytrack head\n\tevent 0 open flat 1\nend\n"
        "begin recognizer volume\n\tset threshold 0.4\n\tlink extreme head open\nend\n"
    ),
}
BAD_BYTES = b"fps 24\nsound caf\xe9.wav\nbegin keytrack h\xff\n\tevent 1 a flat 1\nend\n"


def _write(folder: Path, name: str, data: bytes) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / name).write_bytes(data)


def text_seeds() -> dict[str, bytes]:
    out = {
        "frog.track": (DEMO / "frog.track").read_bytes(),
        "frog.keyset": (DEMO / "frog.keyset").read_bytes(),
        "classic_frog.track": (ROOT / "tests" / "editor" / "classic_frog.track").read_bytes(),
        "bad_utf8.track": BAD_BYTES,
        "empty": b"",
    }
    out.update({f"{k}.txt": v.encode("utf-8") for k, v in BROKEN.items()})
    return out


def sounds() -> dict[str, bytes]:
    t = np.arange(64) / 8000.0
    mono = (0.5 * np.sin(2 * np.pi * 440 * t)).astype("float32")
    stereo = np.stack([mono, -mono], axis=1)
    out = {}
    for name, data, fmt, subtype in [
        ("pcm16.wav", mono, "WAV", "PCM_16"),
        ("u8.wav", mono, "WAV", "PCM_U8"),
        ("pcm24_stereo.wav", stereo, "WAV", "PCM_24"),
        ("float.wav", mono, "WAV", "FLOAT"),
        ("ulaw.wav", mono, "WAV", "ULAW"),
        ("pcm16.aiff", stereo, "AIFF", "PCM_16"),
        ("pcm16.au", mono, "AU", "PCM_16"),
        ("pcm16.flac", mono, "FLAC", "PCM_16"),
    ]:
        buf = io.BytesIO()
        sf.write(buf, data, 8000, format=fmt, subtype=subtype)
        out[name] = buf.getvalue()
    out["frog_head.wav"] = (DEMO / "sound" / "frog.wav").read_bytes()[:1024]  # truncated
    return out


def images() -> dict[str, bytes]:
    from soundsync_tui.images.pix import encode_pix

    rng = np.random.default_rng(13)
    rgb = rng.integers(0, 256, (6, 8, 3), dtype=np.uint8)
    out = {}
    for name, im in [
        ("rgb.png", Image.fromarray(rgb)),
        ("rgba.png", Image.fromarray(np.dstack([rgb, rgb[:, :, :1]]), "RGBA")),
        ("grey.png", Image.fromarray(rgb[:, :, 0], "L")),
        ("palette.png", Image.fromarray(rgb).convert("P", palette=Image.ADAPTIVE, colors=4)),
        ("grey16.png", Image.fromarray(rgb[:, :, 0].astype(np.uint16) * 257)),
    ]:
        buf = io.BytesIO()
        im.save(buf, format="PNG")
        out[name] = buf.getvalue()
    out["rgb24.pix"] = encode_pix(rgb, bits=24)
    out["grey8.pix"] = encode_pix(rgb, bits=8)
    out["demo_ref.1"] = (DEMO / "pix" / "ref.1").read_bytes()
    out["demo_frog.20"] = (DEMO / "pix" / "frog.20").read_bytes()
    return out


def main() -> None:
    corpus = HERE / "corpus"
    if corpus.exists():
        shutil.rmtree(corpus)
    text = text_seeds()
    for i, (name, data) in enumerate(text.items()):
        _write(corpus / "parser", name, data)
        _write(corpus / "views", name, data)
        # four bytes that choose the edits (fuzz.targets.edits), then the file
        _write(corpus / "edits", name, bytes([i, 7 * i % 256, 13, 1]) + data)
    for name, data in sounds().items():
        _write(corpus / "sound", name, data)
    for name, data in images().items():
        _write(corpus / "image", name, data)
    total = sum(p.stat().st_size for p in corpus.rglob("*") if p.is_file())
    print(f"{sum(1 for p in corpus.rglob('*') if p.is_file())} seeds, {total} bytes")


if __name__ == "__main__":
    main()
