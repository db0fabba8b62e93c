"""The side panel of the editor: the keyshape palette and the pose preview
(from the image widgets), kept in step with the playhead and current lane."""

from __future__ import annotations

from textual.css.query import NoMatches


def side_widgets(services, session):
    from ..widgets.palette import KeyPalette
    from ..widgets.preview import PosePreview

    mode = "ascii" if services.ascii_only else "truecolor"
    current = session.lane_name()
    protocol = services.graphics
    yield PosePreview(
        session.keysets,
        session.project,
        session.track,
        current_keyset=current,
        image_size=(10, 5),
        mode=mode,
        protocol=protocol,
        id="preview",
    )
    yield KeyPalette(
        session.keysets,
        session.project,
        current,
        thumb_size=(8, 4),
        mode=mode,
        protocol=protocol,
        id="palette",
    )


def show_pose(screen, session, frame: int) -> None:
    try:
        palette = screen.query_one("#palette")
    except NoMatches:
        return
    palette.set_active(session.active_keys(frame))
    try:
        screen.query_one("#preview").show_frame(frame)
    except NoMatches:
        pass


def lane_changed(screen, session) -> None:
    try:
        palette = screen.query_one("#palette")
    except NoMatches:
        return
    name = session.lane_name()
    if name is not None and name != palette.current_keyset:
        palette.current_keyset = name


def key_strip(session, width: int, ascii_only: bool):
    """The one-line key strip shown when the side panel does not fit: the
    current lane's keys by number and name, the key in effect at the playhead
    highlighted; cut to ``width`` cells."""
    from rich.text import Text

    from ..model.text import cells, shown

    text = Text(no_wrap=True, overflow="crop")
    ks = session.keyset_of()
    name = session.lane_name()
    if ks is None:
        text.append(" no keyset for this lane" if name else " marks: m then a character", "dim")
        return text
    active = session.active_keys().get(name)
    text.append(f" {cells(shown(ks.name), ascii_only)}:", style="bold")
    for i, key in enumerate(ks.keys[:9]):
        label = f" {i + 1} {cells(shown(key.name), ascii_only)} "
        text.append(" ")
        text.append(label, style="reverse bold" if key.name == active else "")
    text.truncate(max(0, width), overflow="crop")
    return text
