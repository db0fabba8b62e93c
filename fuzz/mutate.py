"""A small Python-side mutator, for runs without atheris (no compiler needed):
byte flips, insertions and deletions, interesting bytes and numbers, lines
duplicated, dropped or swapped, tokens of the file format, chunks spliced from
another seed.  Deterministic for a given ``random.Random``."""

from __future__ import annotations

import random

TOKENS = [
    b"begin ",
    b"end",
    b"end keytrack",
    b"begin keytrack head\n",
    b"begin marktrack\n",
    b"begin keyset mouth\n",
    b"\tevent ",
    b"  mark ",
    b"fps ",
    b"sound ",
    b"key ",
    b"wire ",
    b"closed flat 1.0",
    b" linear ",
    b" smooth ",
    b"#",
    b"\r",
    b"\r\n",
    b"\n",
    b"\t",
    b"\x00",
    b"\xff\xfe",
    b"\xef\xbb\xbf",
    b"\xc3\xa9",
    b"\xe2\x80\xae",
    b"\x1b[31m",
    b"\x9b",
    b"1e300",
    b"-1e15",
    b"nan",
    b"inf",
    b"0",
    b"-0.0",
    b"2147483647",
    b"4294967296",
    b"0.5",
    b"00:00:01:00",
]
INTERESTING = [0, 1, 0x7F, 0x80, 0xFF, 0xFFFF, 0x7FFFFFFF, 0xFFFFFFFF, 2**31, 2**32 - 2]


def mutate(data: bytes, rng: random.Random, others: list[bytes] = (), max_len: int = 8192) -> bytes:
    """One to four random changes to ``data``."""
    buf = bytearray(data)
    for _ in range(1 + rng.randrange(4)):
        _one(buf, rng, others)
    return bytes(buf[:max_len])


def _one(buf: bytearray, rng: random.Random, others) -> None:
    n = len(buf)
    op = rng.randrange(11)
    at = rng.randrange(n + 1)
    if op == 0 and n:  # flip a bit
        i = rng.randrange(n)
        buf[i] ^= 1 << rng.randrange(8)
    elif op == 1 and n:  # a random byte
        buf[rng.randrange(n)] = rng.randrange(256)
    elif op == 2:  # insert random bytes
        buf[at:at] = bytes(rng.randrange(256) for _ in range(1 + rng.randrange(8)))
    elif op == 3 and n:  # delete a run
        del buf[at : at + 1 + rng.randrange(16)]
    elif op == 4:  # a token of the format
        buf[at:at] = rng.choice(TOKENS)
    elif op == 5 and n >= 4:  # an interesting 16- or 32-bit number, either order
        width = rng.choice((2, 4))
        i = rng.randrange(max(1, n - width + 1))
        value = rng.choice(INTERESTING) & ((1 << (8 * width)) - 1)
        buf[i : i + width] = value.to_bytes(width, rng.choice(("little", "big")))
    elif op == 6:  # duplicate, drop or swap lines
        lines = bytes(buf).split(b"\n")
        if len(lines) > 1:
            i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
            how = rng.randrange(3)
            if how == 0:
                lines.insert(j, lines[i])
            elif how == 1:
                del lines[i]
            else:
                lines[i], lines[j] = lines[j], lines[i]
            buf[:] = b"\n".join(lines)
    elif op == 7 and others:  # splice a chunk of another seed
        other = rng.choice(others)
        if other:
            i = rng.randrange(len(other))
            buf[at:at] = other[i : i + 1 + rng.randrange(64)]
    elif op == 8 and n:  # truncate
        del buf[rng.randrange(n) :]
    elif op == 9 and n:  # repeat a chunk
        i = rng.randrange(n)
        buf[at:at] = buf[i : i + 1 + rng.randrange(32)] * (1 + rng.randrange(4))
    elif n:  # change a digit
        digits = [i for i in range(n) if 0x30 <= buf[i] <= 0x39]
        if digits:
            buf[rng.choice(digits)] = rng.choice(b"0123456789-.e")
