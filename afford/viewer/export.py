"""A shareable file of a replay: viser's scene serializer, as a `.viser` recording or as one
self-contained `.html` page (viser's client with the recording inside) that any browser opens
without afford or a server.
"""

from __future__ import annotations

from pathlib import Path

from afford.errors import DataError
from afford.untrusted.file_failure import cannot_write
from afford.viewer.app import Viewer
from afford.viewer.world import Frame

FORMATS = (".html", ".htm", ".viser")


def export_replay(viewer: Viewer, frames: list[Frame], path: str | Path, fps: float = 20.0) -> int:
    """Record the frames at `fps` into `path` (.html or .viser); returns the bytes written.

    Raises:
        DataError: an unknown suffix or a file that cannot be written.
    """
    p = Path(path)
    if p.suffix.lower() not in FORMATS:
        raise DataError(f"unknown export format {p.suffix!r}; use .html (a page) or .viser "
                        "(a recording for viser's player)", file=str(p))
    ser = viewer.server.get_scene_serializer()
    step, next_t, last = 1.0 / fps, None, None
    for f in frames:
        if next_t is not None and f.t < next_t:
            continue
        if last is not None:
            ser.insert_sleep(max(0.0, f.t - last))
        viewer.show(f)
        last, next_t = f.t, f.t + step
    data = ser.as_html().encode("utf-8") if p.suffix.lower() != ".viser" else ser.serialize()
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(data)
    except OSError as e:
        raise DataError(cannot_write(e, "the export"), file=str(p)) from None
    return len(data)
