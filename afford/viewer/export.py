"""A shareable file of a replay: viser's scene serializer, as a `.viser` recording or as one
self-contained `.html` page (viser's client with the recording inside) that any browser opens
without afford or a server.

The page also carries the side panel (afford.viewer.export_panel): the serializer records
no GUI, so the panel is HTML written into the page, moved along by the player's own clock.
The scene's own label near the robot (state and intention) is recorded too, so a `.viser`
recording played elsewhere still names the state.
"""

from __future__ import annotations

from pathlib import Path

from afford.errors import DataError
from afford.untrusted.file_failure import cannot_write
from afford.viewer.app import Viewer
from afford.viewer.export_panel import panel_page, with_panel
from afford.viewer.world import Frame

FORMATS = (".html", ".htm", ".viser")
ALIGN_S = 1.0  # a log starting later than this [s] plays from its first tick at the player's 0


def export_replay(viewer: Viewer, frames: list[Frame], path: str | Path, fps: float = 20.0) -> int:
    """Record the frames at `fps` into `path` (.html or .viser); returns the bytes written.

    Raises:
        DataError: an unknown suffix or a file that cannot be written.
    """
    p = Path(path)
    if p.suffix.lower() not in FORMATS:
        raise DataError(f"unknown export format {p.suffix!r}; use .html (a page) or .viser "
                        "(a recording for viser's player)", file=str(p))
    page = p.suffix.lower() != ".viser"
    ser = viewer.server.get_scene_serializer()
    step, next_t, last = 1.0 / fps, None, None
    # the player's clock is the log's: a log whose first tick is a moment after 0 (simulate's
    # is at 0.01 s) starts after as long a pause; one that starts late starts at once
    origin = 0.0 if frames and 0.0 <= frames[0].t <= ALIGN_S else (frames[0].t if frames else 0.0)
    if frames and origin == 0.0 and frames[0].t > 0.0:
        ser.insert_sleep(frames[0].t)
    recorded: list[Frame] = []
    for f in frames:
        if next_t is not None and f.t < next_t:
            continue
        if last is not None:
            ser.insert_sleep(max(0.0, f.t - last))
        viewer.show(f)
        recorded.append(f)
        last, next_t = f.t, f.t + step
    if page:
        panel = panel_page(viewer.world, recorded, viewer.title, viewer.panel.picture, frames,
                           origin)
        data = with_panel(ser.as_html(), panel).encode("utf-8")
    else:
        data = ser.serialize()
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(data)
    except OSError as e:
        raise DataError(cannot_write(e, "the export"), file=str(p)) from None
    return len(data)

