"""Reading scene files: pick the front end by suffix, bound the size, then validate."""

from __future__ import annotations

import errno
import hashlib
import os
import stat
from pathlib import Path

from afford.compiler.gcpause import gc_paused
from afford.errors import Diagnostic, SceneError, Span
from afford.scene.limits import MAX_EDGES, MAX_FILE_BYTES
from afford.scene.model import Scene
from afford.scene.spanned_tree import Node
from afford.untrusted.file_failure import cannot_read
from afford.untrusted.shown_name import shown

YAML_SUFFIXES = (".yaml", ".yml")
DSL_SUFFIXES = (".afford",)


def read_capped(path: str | Path, cap: int) -> bytes:
    """At most `cap` + 1 bytes of a file, whatever it is: a regular file, a pipe, /dev/zero.

    The size in `stat` is not trusted (a device or a FIFO reports 0): the read itself stops
    one byte past the cap, so a caller can tell "too large" from "exactly the cap". A FIFO
    is opened without waiting for a writer (none: it reads as empty). OSError passes through.
    """
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    try:
        if stat.S_ISDIR(os.fstat(fd).st_mode):
            raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), str(path))
        os.set_blocking(fd, True)
        chunks, left = [], cap + 1
        while left > 0:
            chunk = os.read(fd, min(left, 1 << 16))
            if not chunk:
                break
            chunks.append(chunk)
            left -= len(chunk)
        return b"".join(chunks)
    finally:
        os.close(fd)


def read_text(path: str | Path) -> tuple[str, str]:
    """The file's text and its sha256; SceneError if unreadable, too large or not UTF-8."""
    name = str(path)
    try:
        data = read_capped(path, MAX_FILE_BYTES)
    except FileNotFoundError:
        raise SceneError([Diagnostic(None, f"{shown(name)}: no such file; give the path of a scene file "
                                           "(.yaml, .yml or .afford)")]) from None
    except IsADirectoryError:
        raise SceneError([Diagnostic(None, f"{shown(name)}: is a folder, not a scene file; give a "
                                           ".yaml, .yml or .afford file in it")]) from None
    except OSError as err:
        raise SceneError([Diagnostic(None, f"{shown(name)}: {cannot_read(err)}")]) from None
    if len(data) > MAX_FILE_BYTES:
        raise SceneError([Diagnostic(Span(name, 1, 1), f"the file holds more than {MAX_FILE_BYTES} bytes; "
                                     f"a scene may be at most {MAX_FILE_BYTES} bytes (afford.scene.limits.MAX_FILE_BYTES)")])
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        before = data[: err.start].replace(b"\r\n", b"\n").replace(b"\r", b"\n")  # CR-only files too
        line = before.count(b"\n") + 1
        col = len(before) - (before.rfind(b"\n") + 1) + 1
        raise SceneError([Diagnostic(Span(name, line, col), "not UTF-8 text; save the scene as UTF-8")]) from None
    text = text.removeprefix("\ufeff")
    return text, hashlib.sha256(data).hexdigest()


def parse_text(text: str, filename: str) -> Node:
    """Text -> spanned tree by the file name's suffix (YAML unless it ends in .afford)."""
    if filename.endswith(DSL_SUFFIXES):
        from afford.scene.dsl_parser import parse_tree

        return parse_tree(text, filename)
    from afford.scene.yaml_reader import parse_yaml

    return parse_yaml(text, filename)


def read_tree(path: str | Path) -> Node:
    text, _ = read_text(path)
    return parse_text(text, str(path))


def check_suffix(path: str | Path) -> None:
    name = str(path)
    if not name.endswith(YAML_SUFFIXES + DSL_SUFFIXES):
        raise SceneError([Diagnostic(None, f"{shown(name)}: unknown scene file type; use .yaml, .yml or .afford")])


def load_scene_with_warnings(path: str | Path, max_edges: int = MAX_EDGES) -> tuple[Scene, list[Diagnostic]]:
    """Parse and validate a scene file; return the model and the warnings.

    `max_edges` bounds what the scene may expand into (afford.scene.limits.MAX_EDGES).
    """
    from afford.scene.validate import build_scene

    check_suffix(path)
    text, digest = read_text(path)
    with gc_paused():
        tree = parse_text(text, str(path))
        return build_scene(tree, source=str(path), sha256=digest, max_edges=max_edges)


def load_scene(path: str | Path, max_edges: int = MAX_EDGES) -> Scene:
    """Parse and validate a scene file (YAML or .afford). Raises SceneError with every problem."""
    return load_scene_with_warnings(path, max_edges)[0]


def loads_scene(text: str, filename: str = "<string>", max_edges: int = MAX_EDGES) -> tuple[Scene, list[Diagnostic]]:
    """Parse and validate scene text; the file name's suffix picks the front end."""
    from afford.scene.validate import build_scene

    if len(text.encode("utf-8")) > MAX_FILE_BYTES:
        raise SceneError([Diagnostic(Span(filename, 1, 1), f"a scene may be at most {MAX_FILE_BYTES} bytes")])
    digest = hashlib.sha256(text.encode("utf-8")).hexdigest()
    with gc_paused():
        return build_scene(parse_text(text, filename), source=filename, sha256=digest, max_edges=max_edges)
