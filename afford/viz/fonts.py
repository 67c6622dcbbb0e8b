"""Graphviz's fonts: a fontconfig set-up that holds only matplotlib's DejaVu Sans.

Graphviz measures every label with the fonts fontconfig offers, so with the machine's own
fonts the boxes, and so the bytes of a picture, would differ from machine to machine. The
set-up (links to the fonts, fontconfig's configuration and its cache) lives in the user's
cache folder, or a temporary one removed at exit where that is not writable, so that the
fontconfig bundled with pygraphviz writes nothing into the system's font folders.
"""

from __future__ import annotations

import atexit
import contextlib
import hashlib
import os
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Iterator
from xml.sax.saxutils import escape

from afford.user_cache import user_cache

SETUP_VERSION = "1"  # part of the folder's name: a new set-up never reads an old one
FACES = ("DejaVuSans.ttf", "DejaVuSans-Bold.ttf", "DejaVuSans-Oblique.ttf", "DejaVuSans-BoldOblique.ttf")

_config: Path | None = None


def _make_config() -> Path:
    import matplotlib

    ttf = Path(matplotlib.get_data_path()) / "fonts" / "ttf"
    key = hashlib.sha256(f"{SETUP_VERSION}|{ttf}".encode()).hexdigest()[:16]
    try:
        return _write_config(user_cache("fonts", key), ttf)
    except OSError:  # no writable cache folder: a private one for this process
        home = Path(tempfile.mkdtemp(prefix="afford-fonts-"))
        atexit.register(shutil.rmtree, home, True)
        return _write_config(home, ttf)


def _write_config(home: Path, ttf: Path) -> Path:
    """The set-up in `home` (made if missing; several processes may make it at once)."""
    fonts = home / "fonts"
    fonts.mkdir(parents=True, exist_ok=True)
    for face in FACES:
        if (fonts / face).exists():
            continue
        try:
            os.symlink(ttf / face, fonts / face)
        except FileExistsError:
            pass  # another process linked it just now
        except OSError:  # no symbolic links here (Windows without the right): a copy
            shutil.copyfile(ttf / face, fonts / face)
    conf = home / "fonts.conf"
    text = ('<?xml version="1.0"?>\n<fontconfig>\n'
            f"  <dir>{escape(str(fonts))}</dir>\n  <cachedir>{escape(str(home / 'cache'))}</cachedir>\n"
            '  <match target="pattern"><edit name="family" mode="assign_replace">'
            "<string>DejaVu Sans</string></edit></match>\n</fontconfig>\n")
    if not conf.is_file() or conf.read_text(encoding="utf-8") != text:
        tmp = conf.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, conf)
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
