"""The core model: lossless block files, keyset and track views, validation,
time, curves and undoable edits.  Knows nothing of audio, images or Textual."""

from . import timing
from .blockfile import Block, Document, Line, dump, dump_bytes, parse
from .curves import dominant_key, weights_at
from .diagnostics import ERROR, WARNING, Diagnostic, has_errors
from .edits import (
    ChangeFps,
    Compound,
    DeleteEvent,
    DeleteEvents,
    DeleteMark,
    DeleteMarks,
    Edit,
    EditError,
    History,
    InsertEvent,
    InsertMark,
    MoveEvent,
    MoveEvents,
    MoveMark,
    MoveMarks,
    ReplaceRange,
    RetimeEvents,
    RetimeMarks,
    SetEventKey,
    SetEvents,
    SetEventSmooth,
    SetEventValue,
    SetRecognizerConfig,
    ShiftRange,
)
from .keyset import Key, Keyset, KeysetFile, load_keyset, parse_keyset, read_keyset
from .project import NameEscapes, Project
from .recognizer_links import Link, RecognizerConfig
from .save import atomic_write, save
from .track import (
    SMOOTH_TYPES,
    Event,
    Keytrack,
    Mark,
    TrackFile,
    load_track,
    new_track,
    parse_track,
    read_track,
)

__all__ = [
    "timing", "Block", "Document", "Line", "dump", "dump_bytes", "parse", "dominant_key",
    "weights_at", "ERROR", "WARNING", "Diagnostic", "has_errors", "ChangeFps", "Compound",
    "DeleteEvents", "DeleteMarks", "Edit", "EditError", "History", "InsertEvent", "InsertMark",
    "MoveEvents", "MoveMarks", "ReplaceRange", "RetimeEvents", "SetEvents",
    "SetRecognizerConfig", "ShiftRange", "Key", "Keyset", "KeysetFile", "load_keyset",
    "parse_keyset", "read_keyset", "NameEscapes", "Project", "Link", "RecognizerConfig",
    "atomic_write", "save", "SMOOTH_TYPES", "Event", "Keytrack", "Mark", "TrackFile",
    "load_track", "new_track", "parse_track", "read_track", "DeleteEvent", "DeleteMark",
    "MoveEvent", "MoveMark", "RetimeMarks", "SetEventKey", "SetEventSmooth", "SetEventValue",
]
