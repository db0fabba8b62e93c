"""The editor's layout for its size (#12, 4).

Wide (the side panel fits: 110 columns with images, 70 without): the lanes,
and beside them the palette and the pose preview (or a key list).
Narrow: the lanes take the whole width and a band above the footer holds the
keys: one line a keytrack lane (the current lane first, its keys numbered as
the insert keys, the key in effect at the playhead highlighted in each), and
with images, from :data:`POSE_MIN_HEIGHT` rows, a small picture of the pose
at the playhead (the Mixed picture, :data:`POSE_SIZE` cells, under the lane
names' gutter). The problems panel takes rows only when there are problems
(and 20 rows). The waveform and the keytrack lanes share the rows the rest
leave, so no block of rows stays empty: with rows to spare each lane's value
curve grows (up to 4 rows, :func:`~soundsync_tui.widgets.lane_curve.lane_heights`)
while the waveform keeps half of them and :data:`WAVE_MIN_ROWS`; the waveform
takes what is left. At 80x24 the lanes stay two rows each."""

from __future__ import annotations

from textual.containers import Horizontal, Vertical
from textual.css.query import NoMatches

from ..widgets.key_strip import KeyStrip
from ..widgets.lane_curve import lane_heights
from ..widgets.timeline_draw import GUTTER

CSS = """
EditorScreen { layout: vertical; }
#main { height: 1fr; }
#lanes { width: 1fr; height: 1fr; overflow-y: auto; }
#side { width: 24; height: 1fr; border-left: solid $panel-lighten-2; }
#side.-images { width: 54; }
#side.-hidden { display: none; }
#keys { height: auto; }
#strip { height: 1; background: $panel; }
#strip.-hidden { display: none; }
#strip.-pose { height: %(rows)d; }
#pose-box { width: %(gutter)d; height: %(rows)d; display: none; }
#strip.-pose #pose-box { display: block; }
#keystrip { width: 1fr; height: 1fr; background: $panel; }
DiagnosticsPanel.-hidden { display: none; }
DiagnosticsPanel.-empty { display: none; }
"""

POSE_SIZE = (GUTTER - 1, 3)
"""The narrow layout's pose picture, in cells: 8 x 3 (8 x 6 half-block pixels,
the demo's 4:3 images whole, as many pixels as a palette thumbnail), under the
lane names' gutter so the key lines start at the first time column."""
POSE_MIN_HEIGHT = 18
"""Fewer rows: the band is the one key line, the rows go to the lanes."""
SIDE_MIN_WIDTH = {True: 110, False: 70}
"""The width from which the side panel shows, with images and without."""
PANEL_ROWS = 5  # the problems panel, when there are problems
WAVE_MIN_ROWS = 14
"""The lanes' curves grow only while the waveform keeps this many rows (at
80x24 it has 12 rows, 15 without images: the lanes stay two rows each there)."""
CSS = CSS % {"rows": POSE_SIZE[1], "gutter": GUTTER}


def band():
    """The narrow layout's band (hidden until :func:`fit_layout` says)."""
    with Horizontal(id="strip", classes="-hidden"):
        yield Vertical(id="pose-box")
        yield KeyStrip("", id="keystrip")


async def mount_panel(screen) -> None:
    """The problems panel, mounted after the first frame (above the footer) and
    hidden until the files are checked, in a worker: it takes rows only when
    there are problems (the OptionList's CSS, styles and drawing are not
    needed for the first frame).  The check starts first (the panel is in the
    screen at once, so the result finds it, mounted or about to be)."""
    from textual.widgets import Footer

    from ..widgets.diagnostics_panel import DiagnosticsPanel

    panel = DiagnosticsPanel(id="diagnostics")
    panel.set_class(True, "-empty")
    panel.set_class(screen.size.height < 20, "-hidden")
    mounted = screen.mount(panel, before=screen.query_one(Footer))
    screen.refresh_diagnostics()
    await mounted


def shows_images(screen) -> bool:
    """The side panel shows the palette and the preview (else a key list)."""
    return bool(screen.services.images and screen.session.keysets is not None)


def mount_images(screen) -> None:
    """The palette and the previews decode images: they are mounted after the
    first frame, so the lanes show at once (the narrow layout's pose when it
    is first wanted, see :func:`_want_pose`)."""
    from .side import show_pose, side_widgets

    if not shows_images(screen):
        return
    side = screen.query_one("#side")
    side.remove_children()
    side.add_class("-images")
    side.mount_all(list(side_widgets(screen.services, screen.session)))
    screen.images_mounted = True
    fit_layout(screen, screen.size.width, screen.size.height)
    screen.call_after_refresh(show_pose, screen, screen.session, screen.session.playhead)


def take_session(screen) -> None:
    """The screen's widgets take its new session and view (EditorScreen.reload)
    without a recompose, so that the focused timeline and the key bindings stay
    and a key typed meanwhile reaches the new session: the information bar and
    the timeline in place; the side panel's and the band's widgets of the old
    session go, and the key list or the images (``mount_images``) come for the
    new one once they are gone (the same ids are mounted again)."""
    from ..widgets.infobar import InfoBar
    from .side import key_list_widget

    info = screen.query_one(InfoBar)
    info.session, info.view = screen.session, screen.view
    screen.timeline.show_session(screen.session, screen.view)
    screen.images_mounted = False
    screen.sessions_taken = taken = screen.sessions_taken + 1
    side = screen.query_one("#side")
    side.remove_class("-images")
    gone = [side.remove_children(), screen.query_one("#pose-box").remove_children()]

    async def remount() -> None:
        for removal in gone:
            await removal
        if taken != screen.sessions_taken or screen._pruning:  # a newer one, or the app ends
            return
        if shows_images(screen):
            mount_images(screen)
        else:
            await side.mount(key_list_widget(screen.session))

    screen.call_next(remount)


def _want_pose(screen) -> None:
    """Mount the narrow layout's pose picture, once, when it is wanted."""
    box = screen.query_one("#pose-box")
    if box.children or not screen.images_mounted:
        return
    box.mount(pose_widget(screen.services, screen.session))


def pose_widget(services, session):
    """The narrow layout's pose: the Mixed picture alone, in :data:`POSE_SIZE` cells, no
    frame or caption."""
    from ..widgets.preview import PosePreview

    return PosePreview(
        session.keysets,
        session.project,
        session.track,
        current_keyset=session.lane_name(),
        image_size=POSE_SIZE,
        mode="ascii" if services.ascii_only else "truecolor",
        protocol=services.graphics,
        compact=True,
        id="pose",
    )


def fit_layout(screen, width: int, height: int) -> None:
    """Lay the editor out for ``width`` x ``height`` (see the module's text)."""
    from ..widgets.diagnostics_panel import DiagnosticsPanel
    from .side import show_pose

    side = screen.query_one("#side")
    # the threshold of the panel it will hold (the images arrive after the first
    # frame): deciding by what it holds now made it show, then hide, at 70-109
    images = side.has_class("-images") or shows_images(screen)
    narrow = width < SIDE_MIN_WIDTH[images]
    pose = narrow and images and height >= POSE_MIN_HEIGHT
    side.set_class(narrow, "-hidden")
    strip = screen.query_one("#strip")
    strip.set_class(not narrow, "-hidden")
    strip.set_class(pose, "-pose")
    if pose:
        _want_pose(screen)
    try:
        panel = screen.query_one(DiagnosticsPanel)
    except NoMatches:  # before the first frame (mount_panel)
        panel = None
    else:
        panel.set_class(height < 20, "-hidden")
    used = 2 + (0 if not narrow else POSE_SIZE[1] if pose else 1)  # bar, footer, band
    if height >= 20 and panel is not None and panel.items:
        used += PANEL_ROWS
    shared = height - used - 3  # less the ruler and the mark lane
    timeline = screen.timeline
    curve, wave = lane_heights(shared, len(screen.session.lane_names), WAVE_MIN_ROWS)
    timeline.curve_rows, timeline.wave_height = curve, wave
    timeline.refresh_all()
    timeline.refresh(layout=True)
    show_key_strip(screen)
    show_pose(screen, screen.session, screen.session.playhead)  # what was hidden shows it


def strip_lines(session, width: int, ascii_only: bool, rows: int = 1, hits=None):
    """The band's key lines, ``rows`` at most, each cut to ``width`` cells: the
    current lane's keys by number and name, then the other keytrack lanes'
    keys by name; in each the key in effect at the playhead highlighted.
    ``hits``: a list given the ``(row, first cell, end cell, keyset, key)`` of
    each key shown (what a click on the strip chooses)."""
    from rich.cells import cell_len
    from rich.text import Text

    from ..model.text import cells, shown

    def line(name, ks, current, row):
        text = Text(no_wrap=True, overflow="crop")
        text.append(f" {cells(shown(name), ascii_only)}:", style="bold" if current else "")
        for i, key in enumerate(ks.keys[:9] if current else ks.keys):
            label = cells(shown(key.name), ascii_only)
            label = f" {i + 1} {label} " if current else f" {label} "
            text.append(" ")
            if hits is not None and text.cell_len < width:
                start = text.cell_len
                hits.append((row, start, min(width, start + cell_len(label)), name, key.name))
            if key.name == active.get(name):
                text.append(label, style="reverse bold" if current else "reverse")
            else:
                text.append(label)
        text.truncate(max(0, width), overflow="crop")
        return text

    active = session.active_keys()
    ks, name = session.keyset_of(), session.lane_name()
    if ks is None:
        note = " no keyset for this lane" if name else " marks: m then a character"
        first = Text(note, style="dim", no_wrap=True)
        first.truncate(max(0, width), overflow="crop")
        lines = [first]
    else:
        lines = [line(name, ks, True, 0)]
    for lane, other in enumerate(session.lane_names):
        other_ks = session.keyset_of(lane)
        if len(lines) < rows and other != name and other_ks is not None:
            lines.append(line(other, other_ks, False, len(lines)))
    return Text("\n", no_wrap=True).join(lines) if len(lines) > 1 else lines[0]


def show_key_strip(screen) -> None:
    try:
        strip = screen.query_one("#strip")
    except NoMatches:
        return
    if strip.has_class("-hidden"):
        return
    rows = POSE_SIZE[1] if strip.has_class("-pose") else 1
    width = screen.size.width - (GUTTER if rows > 1 else 0)
    hits: list = []
    text = strip_lines(screen.session, width, screen.services.ascii_only, rows, hits)
    screen.query_one("#keystrip").show(text, hits)
