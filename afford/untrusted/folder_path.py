"""A file name written in a scene (a mesh, a URDF), read again from a compiled spec: it must stay
inside the scene's folder."""

from __future__ import annotations


def inside_folder(path: str) -> bool:
    """Whether `path` is relative and stays inside its folder: no absolute path, no drive or
    scheme (':'), no '..' part, no control character, quote or backslash."""
    parts = path.replace("\\", "/").split("/")
    return not (path.startswith("/") or ":" in path or ".." in parts
                or any(ord(c) < 32 or c in '"\\' for c in path))
