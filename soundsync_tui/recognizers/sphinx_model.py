"""Readers for the parts of PocketSphinx's en-us acoustic model that the phone-loop
posteriors need: the base (context-independent) phones and their senones from the
binary model definition (``mdef``), the phones' transition matrices, and the
per-frame senone scores PocketSphinx writes when asked to (``senlogdir``).

The formats are Sphinx-3's: binary files with a text header ending in ``endhdr``
and a byte-order word; the binary ``mdef`` is described in its own header.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from .base import RecognizerError

_BYTE_ORDER = 0x11223344
SCORE_UNIT = 1024 * np.log(1.0001)  # a logged senone score step, in nats (shift 10, base 1.0001)
MISSING = 32767  # a senone that was not scored in a frame


@dataclass(frozen=True)
class BasePhones:
    """The model's base phones in its own order; phone ``i`` has ``states`` emitting
    states whose senones are ``senones[i]``."""

    names: tuple[str, ...]
    senones: np.ndarray  # (phones, states) senone ids
    tmat: np.ndarray  # (phones,) transition matrix id of each phone


def _header_end(data: bytes, what: str) -> int:
    end = data.find(b"endhdr\n")
    if end < 0:
        raise RecognizerError(f"{what}: no endhdr in its header")
    return end + len(b"endhdr\n")


def read_mdef(path: Path) -> BasePhones:
    """The base phones of a binary model definition (``BMDF``)."""
    data = path.read_bytes()
    if data[:4] != b"BMDF":
        raise RecognizerError(f"{path}: not a binary model definition")
    _version, text_len = struct.unpack_from("<ii", data, 4)
    at = 12 + text_len
    n_ci, n_phone, n_emit, _n_ci_sen, _n_sen, _n_tmat, n_sseq, _n_ctx, n_cd_tree, _sil = (
        struct.unpack_from("<10i", data, at)
    )
    at += 40
    names = []
    for _ in range(n_ci):
        end = data.index(b"\0", at)
        names.append(data[at:end].decode("ascii"))
        at = end + 1
    at = (at + 3) // 4 * 4 + 8 * n_cd_tree  # padding, then the triphone tree
    phones = np.frombuffer(data, dtype="<i4", count=3 * n_phone, offset=at).reshape(n_phone, 3)
    at += 12 * n_phone + 4  # (ssid, tmat, attributes) per phone, then the sequence count
    sseq = np.frombuffer(data, dtype="<i2", count=n_sseq * n_emit, offset=at).reshape(
        n_sseq, n_emit
    )
    base = phones[:n_ci]
    return BasePhones(tuple(names), sseq[base[:, 0]].astype(np.int64), base[:, 1].copy())


def read_transition_matrices(path: Path) -> np.ndarray:
    """``(n, states, states + 1)`` transition probabilities, rows normalised."""
    data = path.read_bytes()
    at = _header_end(data, str(path))
    if struct.unpack_from("<I", data, at)[0] != _BYTE_ORDER:
        raise RecognizerError(f"{path}: unexpected byte order")
    n, rows, cols, total = struct.unpack_from("<4i", data, at + 4)
    m = np.frombuffer(data, dtype="<f4", count=total, offset=at + 20).reshape(n, rows, cols)
    m = m.astype(np.float64)
    return m / np.maximum(m.sum(axis=2, keepdims=True), 1e-300)


def read_senone_log(path: Path) -> np.ndarray:
    """Per-frame senone scores PocketSphinx logged, ``(frames, senones)`` int32:
    0 for the frame's best senone, larger is worse, in steps of ``SCORE_UNIT``
    nats; ``MISSING`` where a senone was not scored.

    A frame lists its scored senones as steps from the previous one (one byte
    each); PocketSphinx bridges a gap of more than 255 with extra 255 steps whose
    scores mean nothing.  Those land 255 or more ids past a scored senone, never
    on the base phones' senones (the first ids), which are all that is used.
    """
    data = path.read_bytes()
    at = _header_end(data, str(path))
    header = data[:at].decode("ascii", "replace").split()
    try:
        n_sen = int(header[header.index("n_sen") + 1])
    except (ValueError, IndexError) as exc:
        raise RecognizerError(f"{path}: no n_sen in its header") from exc
    at += 4  # byte-order word
    frames = []
    while at + 2 <= len(data):
        (count,) = struct.unpack_from("<h", data, at)
        at += 2
        if count == n_sen:
            frames.append(np.frombuffer(data, dtype="<i2", count=count, offset=at).astype(np.int32))
            at += 2 * count
            continue
        ids = np.cumsum(np.frombuffer(data, dtype=np.uint8, count=count, offset=at), dtype=np.int64)
        at += count
        row = np.full(n_sen, MISSING, dtype=np.int32)
        row[ids] = np.frombuffer(data, dtype="<i2", count=count, offset=at)
        at += 2 * count
        frames.append(row)
    return np.array(frames, dtype=np.int32).reshape(len(frames), n_sen)


@lru_cache(maxsize=2)
def base_phones(model_dir: str) -> BasePhones:
    return read_mdef(Path(model_dir) / "mdef")


@lru_cache(maxsize=2)
def transition_matrices(model_dir: str) -> np.ndarray:
    return read_transition_matrices(Path(model_dir) / "transition_matrices")
