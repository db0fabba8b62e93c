"""The editor's default keymap as data: every binding has an id (for the
user's keymap file), a description (footer, help screen, command palette)."""

from __future__ import annotations

from pathlib import Path

from textual.binding import Binding

# (keys, action, description, show in footer, id)
KEYMAP: list[tuple[str, str, str, bool, str]] = [
    ("left,h", "frame(-1)", "Previous frame", False, "frame.prev"),
    ("right,l", "frame(1)", "Next frame", False, "frame.next"),
    ("shift+left,H", "frame(-10)", "Back 10 frames", False, "frame.back10"),
    ("shift+right,L", "frame(10)", "Forward 10 frames", False, "frame.fwd10"),
    ("ctrl+left,b", "event(-1)", "Previous event", False, "event.prev"),
    ("ctrl+right,w", "event(1)", "Next event", False, "event.next"),
    ("home", "home", "First frame", False, "frame.home"),
    ("end", "end", "Last frame", False, "frame.end"),
    ("g", "goto", "Go to frame", True, "frame.goto"),
    ("up,k", "lane(-1)", "Lane up", False, "lane.up"),
    ("down,j", "lane(1)", "Lane down", False, "lane.down"),
    ("tab", "lane(1)", "Next lane", False, "lane.next"),
    ("shift+tab", "lane(-1)", "Previous lane", False, "lane.prev"),
    ("v", "select", "Select range", True, "select.toggle"),
    ("escape", "clear_selection", "Clear selection", False, "select.clear"),
    ("plus", "zoom_in", "Zoom in", True, "zoom.in"),
    ("minus", "zoom_out", "Zoom out", True, "zoom.out"),
    ("equals_sign", "zoom_fit", "Fit all", False, "zoom.fit"),
    ("space", "play_view", "Play sel/view", True, "play.view"),
    ("p", "play_from", "Play from playhead", False, "play.from"),
    ("r", "toggle_reverse", "Reverse", False, "play.reverse"),
    ("f", "toggle_fast", "Fast x1.25", False, "play.fast"),
    ("o", "toggle_loop", "Loop/once", False, "play.loop"),
    ("s", "toggle_scrub", "Scrub on/off", True, "play.scrub"),
    ("1", "insert(1)", "Insert key 1", False, "insert.1"),
    ("2", "insert(2)", "Insert key 2", False, "insert.2"),
    ("3", "insert(3)", "Insert key 3", False, "insert.3"),
    ("4", "insert(4)", "Insert key 4", False, "insert.4"),
    ("5", "insert(5)", "Insert key 5", False, "insert.5"),
    ("6", "insert(6)", "Insert key 6", False, "insert.6"),
    ("7", "insert(7)", "Insert key 7", False, "insert.7"),
    ("8", "insert(8)", "Insert key 8", False, "insert.8"),
    ("9", "insert(9)", "Insert key 9", False, "insert.9"),
    ("i,enter", "choose_key", "Insert key…", True, "insert.choose"),
    ("x,delete", "delete", "Delete", True, "edit.delete"),
    ("less_than_sign", "move(-1)", "Move 1 earlier", False, "edit.earlier"),
    ("greater_than_sign", "move(1)", "Move 1 later", False, "edit.later"),
    ("alt+left", "move(-10)", "Move 10 earlier", False, "edit.earlier10"),
    ("alt+right", "move(10)", "Move 10 later", False, "edit.later10"),
    ("t", "cycle_smooth", "Cycle smoothing", True, "edit.smooth"),
    ("left_square_bracket", "nudge(-0.1)", "Value -0.1", False, "edit.value_down"),
    ("right_square_bracket", "nudge(0.1)", "Value +0.1", False, "edit.value_up"),
    ("e", "edit_event", "Edit event…", False, "edit.exact"),
    ("m", "mark", "Mark", True, "mark.insert"),
    ("ctrl+c", "copy", "Copy", False, "clip.copy"),
    ("ctrl+x", "cut", "Cut", False, "clip.cut"),
    ("ctrl+v", "paste", "Paste", False, "clip.paste"),
    ("ctrl+z,u", "undo", "Undo", True, "history.undo"),
    ("ctrl+y,ctrl+r", "redo", "Redo", False, "history.redo"),
    ("R", "recognize", "Recognize…", False, "recognize.open"),
    ("alt+f", "reference", "Reference sequence…", False, "preview.reference"),
    ("alt+1", "window('keyset')", "Keyset window on/off", False, "preview.keyset"),
    ("alt+2", "window('mixed')", "Mixed window on/off", False, "preview.mixed"),
    ("alt+3", "window('reference')", "Reference window on/off", False, "preview.reference_window"),
    ("ctrl+s", "save", "Save", True, "file.save"),
    ("ctrl+o", "open", "Open…", False, "file.open"),
    ("alt+i", "import_cues", "Import…", False, "file.import"),
    ("alt+e", "export_track", "Export…", False, "file.export"),
    ("question_mark", "help", "Help", True, "app.help"),
    ("q", "quit_editor", "Quit", True, "app.quit"),
]


def bindings() -> list[Binding]:
    return [
        Binding(
            keys, action, desc, show=show, id=ident, priority=keys in ("tab", "shift+tab", "ctrl+c")
        )
        for keys, action, desc, show, ident in KEYMAP
    ]


def config_path() -> Path:
    from platformdirs import user_config_dir

    return Path(user_config_dir("soundsync-tui")) / "keymap.toml"


def load_user_keymap(path: Path | None = None) -> tuple[dict[str, str], list[str]]:
    """``{binding id: "keys"}`` from the user's keymap file, and problems found.

    The file is TOML::

        [keys]
        "frame.next" = "right,n"
        "edit.delete" = "x,d"
    """
    path = path or config_path()
    if not path.is_file():
        return {}, []
    import tomllib  # only when there is a keymap file (it takes a while to import)

    problems = []
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        return {}, [f"{path}: {exc}"]
    keys = data.get("keys", {})
    known = {ident for *_, ident in KEYMAP}
    out = {}
    if not isinstance(keys, dict):
        return {}, [f"{path}: [keys] must be a table"]
    for ident, value in keys.items():
        if ident not in known:
            problems.append(f"{path}: unknown binding id '{ident}'")
        elif not isinstance(value, str) or not value.strip():
            problems.append(f"{path}: keys for '{ident}' must be a string like \"x,d\"")
        else:
            out[ident] = value
    return out, problems
