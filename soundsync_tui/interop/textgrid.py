"""Praat TextGrids, through praatio (what forced aligners such as the Montreal
Forced Aligner write).

Reading: an interval tier named ``words`` gives marks (each word's first
letter at its start); an interval tier named ``phones`` (or ``phonemes``)
gives cues for the target keytrack -- map them with ``--map arpabet:rhubarb``
or ``arpabet:preston``; any other interval tier gives cues under its own name
(a keytrack of that name); point tiers give marks.  Empty intervals are
silence and are left out.  Times are seconds.

Writing: one interval tier per keytrack (each event's hold as an interval)
and a point tier ``marks``, long TextGrid form.
"""

from __future__ import annotations

from .cues import Cue, Cues, InteropError, Word
from .sheet import Sheet

WORD_TIERS = ("words", "word")
PHONE_TIERS = ("phones", "phone", "phonemes")


def read_textgrid(path) -> Cues:
    from praatio import textgrid
    from praatio.utilities import errors

    try:
        tg = textgrid.openTextgrid(str(path), includeEmptyIntervals=False, reportingMode="silence")
    except (errors.PraatioException, ValueError, IndexError, KeyError) as exc:
        raise InteropError(f"{path}: not a TextGrid praatio can read ({exc})") from None
    except UnicodeDecodeError as exc:
        raise InteropError(f"{path}: not UTF-8 or UTF-16 text ({exc.reason})") from None
    cues = Cues("seconds", duration=float(tg.maxTimestamp))
    for name in tg.tierNames:
        tier = tg.getTier(name)
        if tier.tierType == "TextTier":  # a point tier
            cues.words += [Word(float(p.time), None, p.label) for p in tier.entries]
            continue
        entries = [e for e in tier.entries if e.label.strip()]
        if name.lower() in WORD_TIERS:
            cues.words += [Word(float(e.start), float(e.end), e.label.strip()) for e in entries]
        else:
            key = "phones" if name.lower() in PHONE_TIERS else name
            cues.tracks[key] = [Cue(float(e.start), float(e.end), e.label.strip()) for e in entries]
    cues.words.sort(key=lambda w: w.start)
    return cues


def write_textgrid(sheet: Sheet, keytracks: list[str]) -> str:
    from praatio.data_classes.interval_tier import IntervalTier
    from praatio.data_classes.point_tier import PointTier
    from praatio.data_classes.textgrid import Textgrid, _tgToDictionary
    from praatio.utilities import textgrid_io

    end = sheet.seconds(sheet.end)
    tg = Textgrid(0.0, end)
    for name in keytracks:
        entries = [
            (sheet.seconds(c.start), sheet.seconds(c.end), c.key) for c in sheet.tracks[name]
        ]
        tg.addTier(IntervalTier(name, entries, 0.0, end))
    points = [(sheet.seconds(f), c) for f, c in sheet.words]
    tg.addTier(PointTier("marks", points, 0.0, end))
    tg.validate("error")
    # praatio's own save() writes the file in place; we take its text and write
    # it atomically (the writer is pinned with praatio's version in pyproject).
    return textgrid_io.getTextgridAsStr(_tgToDictionary(tg), "long_textgrid", True)
