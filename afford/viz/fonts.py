"""Graphviz's fonts: a fontconfig set-up that holds only matplotlib's DejaVu Sans.

Graphviz measures every label with the fonts fontconfig offers, so with the machine's own
fonts the boxes, and so the bytes of a picture, would differ from machine to machine. The
set-up lives in a private temporary folder (removed at exit), so that the fontconfig bundled
with pygraphviz writes its caches there rather than into the system's font folders.
"""

from __future__ import annotations

import atexit
import contextlib
import os
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Iterator
from xml.sax.saxutils import escape

FACES = ("DejaVuSans.ttf", "DejaVuSans-Bold.ttf", "DejaVuSans-Oblique.ttf", "DejaVuSans-BoldOblique.ttf")

_config: Path | None = None


def _make_config() -> Path:
    import matplotlib

    ttf = Path(matplotlib.get_data_path()) / "fonts" / "ttf"
    home = Path(tempfile.mkdtemp(prefix="afford-fonts-"))
    atexit.register(shutil.rmtree, home, True)
    fonts = home / "fonts"
    fonts.mkdir()
    for face in FACES:
        try:
            os.symlink(ttf / face, fonts / face)
        except OSError:  # no symbolic links here (Windows without the right): a copy
            shutil.copyfile(ttf / face, fonts / face)
    conf = home / "fonts.conf"
    conf.write_text(
        '<?xml version="1.0"?>\n<fontconfig>\n'
        f"  <dir>{escape(str(fonts))}</dir>\n  <cachedir>{escape(str(home / 'cache'))}</cachedir>\n"
        '  <match target="pattern"><edit name="family" mode="assign_replace">'
        "<string>DejaVu Sans</string></edit></match>\n</fontconfig>\n", encoding="utf-8")
    return conf


@contextlib.contextmanager
def dejavu_only() -> Iterator[None]:
    """Inside: fontconfig (on its first use in this process) reads afford's set-up."""
    global _config
    if _config is None:
        _config = _make_config()
    before = os.environ.get("FONTCONFIG_FILE")
    os.environ["FONTCONFIG_FILE"] = str(_config)
    try:
        with _without_fontconfig_warnings():
            yield
    finally:
        if before is None:
            os.environ.pop("FONTCONFIG_FILE", None)
        else:
            os.environ["FONTCONFIG_FILE"] = before


@contextlib.contextmanager
def _without_fontconfig_warnings() -> Iterator[None]:
    """The bundled fontconfig is older than many systems' configuration files and warns, on
    file descriptor 2, about elements it does not know: those lines are dropped, others kept."""
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError):
        yield
        return
    with tempfile.TemporaryFile() as caught:
        os.dup2(caught.fileno(), 2)
        try:
            yield
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            caught.seek(0)
            lines = caught.read().decode("utf-8", "replace").splitlines(keepends=True)
            kept = "".join(line for line in lines if not line.startswith("Fontconfig warning:"))
            if kept:
                sys.stderr.write(kept)
