"""Rhubarb Lip Sync's output: TSV, JSON and XML ``mouthCues``.

Times are seconds, written with two decimals as Rhubarb writes them; the rest
shape is ``X``.  TSV has one ``start<TAB>shape`` line per cue and a closing
row at the end; JSON and XML list ``start``/``end``/``value`` cues.  An
export whose last cue is not the rest shape ends with a rest cue (one frame
long in JSON and XML), as Rhubarb's own output always does.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from xml.sax.saxutils import escape

from .cues import Cue, Cues, fail
from .sheet import Sheet

REST = "X"


def _number(text, path, line) -> float:
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise fail(path, line, f"'{text}' is not a time in seconds") from None
    if not (0 <= value < 1e7):
        raise fail(path, line, f"time {text} is out of range")
    return value


def _track(cues: list[Cue]) -> Cues:
    return Cues("seconds", {"mouth": cues}, duration=cues[-1].end if cues else None)


def read_tsv(text: str, path="<tsv>") -> Cues:
    rows = []
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw.strip("\r\n")
        if not line.strip():
            continue
        parts = line.split("\t")
        if len(parts) != 2 or not parts[1].strip():
            raise fail(path, n, "a Rhubarb TSV line is 'SECONDS<TAB>SHAPE'")
        rows.append((_number(parts[0], path, n), parts[1].strip(), n))
    cues = []
    for i, (t, name, n) in enumerate(rows):
        if cues and t < cues[-1].start:
            raise fail(path, n, "cues are not in time order")
        end = rows[i + 1][0] if i + 1 < len(rows) else None
        cues.append(Cue(t, end, name))
    return _track(cues)


def _from_list(items, path) -> Cues:
    cues = []
    for i, item in enumerate(items, 1):
        if not isinstance(item, dict) or not {"start", "end", "value"} <= set(item):
            raise fail(path, None, f"mouth cue {i} needs start, end and value")
        start = _number(item["start"], path, None)
        end = _number(item["end"], path, None)
        value = str(item["value"]).strip()
        if end < start or not value:
            raise fail(path, None, f"mouth cue {i} ends before it starts or has no value")
        if cues and start < cues[-1].start:
            raise fail(path, None, f"mouth cue {i} is not in time order")
        cues.append(Cue(start, end, value))
    return _track(cues)


def read_json(text: str, path="<json>") -> Cues:
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise fail(path, exc.lineno, f"not JSON: {exc.msg}") from None
    if not isinstance(data, dict) or not isinstance(data.get("mouthCues"), list):
        raise fail(path, None, "no 'mouthCues' list: not Rhubarb JSON")
    return _from_list(data["mouthCues"], path)


def read_xml(text: str, path="<xml>") -> Cues:
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise fail(path, exc.position[0], f"not XML: {exc}") from None
    items = [
        {"start": c.get("start"), "end": c.get("end"), "value": (c.text or "").strip()}
        for c in root.iter("mouthCue")
    ]
    if root.find(".//mouthCues") is None:
        raise fail(path, None, "no <mouthCues>: not Rhubarb XML")
    return _from_list(items, path)


def _cues(sheet: Sheet, keytrack: str, rest: str) -> list[tuple[float, float, str]]:
    out = [(sheet.seconds(c.start), sheet.seconds(c.end), c.key) for c in sheet.tracks[keytrack]]
    if not out or out[-1][2] != rest:
        start = out[-1][1] if out else 0.0
        out.append((start, start + 1 / sheet.fps, rest))
    return out


def write_tsv(sheet: Sheet, keytrack: str, rest: str = REST) -> str:
    cues = [(sheet.seconds(c.start), c.key) for c in sheet.tracks[keytrack]]
    lines = [f"{t:.2f}\t{k}" for t, k in cues]
    if not cues or cues[-1][1] != rest:
        lines.append(f"{sheet.seconds(sheet.end):.2f}\t{rest}")
    return "\n".join(lines) + "\n"


def write_json(sheet: Sheet, keytrack: str, rest: str = REST) -> str:
    cues = _cues(sheet, keytrack, rest)
    body = {
        "metadata": {"soundFile": sheet.sound, "duration": round(cues[-1][1], 2)},
        "mouthCues": [{"start": round(s, 2), "end": round(e, 2), "value": k} for s, e, k in cues],
    }
    return json.dumps(body, indent=2, ensure_ascii=False) + "\n"


def write_xml(sheet: Sheet, keytrack: str, rest: str = REST) -> str:
    cues = _cues(sheet, keytrack, rest)
    lines = [
        '<?xml version="1.0" encoding="utf-8"?>',
        "<rhubarbResult>",
        "  <metadata>",
        f"    <soundFile>{escape(sheet.sound)}</soundFile>",
        f"    <duration>{cues[-1][1]:.2f}</duration>",
        "  </metadata>",
        "  <mouthCues>",
    ]
    lines += [
        f'    <mouthCue start="{s:.2f}" end="{e:.2f}">{escape(k)}</mouthCue>' for s, e, k in cues
    ]
    lines += ["  </mouthCues>", "</rhubarbResult>"]
    return "\n".join(lines) + "\n"
