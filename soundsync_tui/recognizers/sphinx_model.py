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


def read_gaussians(path: Path) -> np.ndarray:
    """Means or variances: ``(codebooks, streams, densities, dims)`` float64 (all
    streams must have the same width)."""
    data = path.read_bytes()
    at = _header_end(data, str(path))
    if struct.unpack_from("<I", data, at)[0] != _BYTE_ORDER:
        raise RecognizerError(f"{path}: unexpected byte order")
    at += 4
    n_cb, n_feat, n_dens = struct.unpack_from("<3i", data, at)
    widths = struct.unpack_from(f"<{n_feat}i", data, at + 12)
    (total,) = struct.unpack_from("<i", data, at + 12 + 4 * n_feat)
    if len(set(widths)) != 1 or total != n_cb * n_dens * sum(widths):
        raise RecognizerError(f"{path}: unexpected layout {n_cb} {n_feat} {n_dens} {widths}")
    values = np.frombuffer(data, dtype="<f4", count=total, offset=at + 16 + 4 * n_feat)
    return values.reshape(n_cb, n_feat, n_dens, widths[0]).astype(np.float64)


@lru_cache(maxsize=2)
def read_mixture_weights(path: Path) -> np.ndarray:
    """A PTM model's mixture weights (``sendump``): ``(streams, densities, senones)``
    probabilities (stored as 8-bit negative logs in ``SCORE_UNIT`` steps), read-only
    and read once per process (the acoustic model's base senones and dialog's
    phone placement both take theirs from it)."""
    data = path.read_bytes()
    at = 0
    features = 0
    clusters = 0
    while True:  # length-prefixed strings up to an empty one
        (n,) = struct.unpack_from("<i", data, at)
        at += 4
        if n == 0:
            break
        text = data[at : at + n].rstrip(b"\0").decode("ascii", "replace")
        at += n
        key, _, value = text.partition(" ")
        if key == "feature_count":
            features = int(value)
        elif key == "cluster_count":
            clusters = int(value)
    n_dens, n_sen = struct.unpack_from("<2i", data, at)
    at += 8
    if clusters or not features or len(data) - at != features * n_dens * n_sen:
        raise RecognizerError(f"{path}: unexpected mixture-weight layout")
    codes = np.frombuffer(data, dtype=np.uint8, offset=at).reshape(features, n_dens, n_sen)
    weights = np.exp(-SCORE_UNIT * codes.astype(np.float64))
    weights.flags.writeable = False
    return weights


def read_cepstra(path: Path, width: int = 13) -> np.ndarray:
    """A Sphinx cepstrum file (as ``mfclogdir`` writes): a float count, then the
    floats, big- or little-endian; ``(frames, width)`` float64."""
    data = path.read_bytes()
    for order in (">", "<"):
        (count,) = struct.unpack_from(order + "i", data, 0) if len(data) >= 4 else (-1,)
        if count >= 0 and 4 + 4 * count == len(data) and count % width == 0:
            values = np.frombuffer(data, dtype=order + "f4", count=count, offset=4)
            return values.reshape(-1, width).astype(np.float64)
    raise RecognizerError(f"{path}: not a cepstrum file")


@dataclass(frozen=True)
class AcousticModel:
    """What scoring the base phones' senones needs: per stream (c, delta, delta-delta)
    the codebooks' Gaussians and the base senones' mixture weights."""

    means: np.ndarray  # (codebooks, streams, densities, dims)
    variances: np.ndarray  # same shape, floored
    weights: np.ndarray  # (streams, densities, base senones)
    phones: BasePhones


VARIANCE_FLOOR = 1e-4  # PocketSphinx's default -varfloor


@lru_cache(maxsize=2)
def acoustic_model(model_dir: str) -> AcousticModel:
    folder = Path(model_dir)
    params = (folder / "feat.params").read_text(encoding="ascii", errors="replace").split()
    want = {"-feat": "1s_c_d_dd", "-svspec": "0-12/13-25/26-38", "-model": "ptm"}
    for key, value in want.items():
        if key in params and params[params.index(key) + 1] != value:
            raise RecognizerError(f"{folder}: {key} is not {value}; only that model is supported")
    phones = base_phones(model_dir)
    means = read_gaussians(folder / "means")
    variances = np.maximum(read_gaussians(folder / "variances"), VARIANCE_FLOOR)
    n_ci_sen = phones.senones.size
    weights = read_mixture_weights(folder / "sendump")[:, :, :n_ci_sen]
    if means.shape[0] != len(phones.names) or phones.senones.max() >= n_ci_sen:
        raise RecognizerError(f"{folder}: one codebook per base phone expected")
    return AcousticModel(means, variances, weights, phones)
