"""Collision meshes MuJoCo cannot read (COLLADA .dae), converted once to STL in a cache folder.

The cache lives under the user's cache directory ($XDG_CACHE_HOME/afford/meshes, else
~/.cache/afford/meshes); a file's name carries a hash of its source path, size and time, so
a changed source is converted again. Writes go through a temporary file and a rename, so two
processes converting the same mesh never leave a half-written one.
"""

from __future__ import annotations

from pathlib import Path

from afford.errors import DataError
from afford.user_cache import converted_mesh, user_cache

READABLE = (".stl", ".obj", ".msh")  # what MuJoCo's mesh decoders take


def cache_dir() -> Path:
    """The folder converted meshes are kept in (created on first use); the viewer's beside them."""
    return user_cache("meshes")


def readable_mesh(source: Path, cache: Path | None = None) -> Path:
    """`source` itself when MuJoCo reads it, else its STL conversion in the cache."""
    if source.suffix.lower() in READABLE:
        return source
    try:
        source.stat()
    except OSError as e:
        raise DataError(f"cannot read the collision mesh: {e.strerror}", file=str(source)) from None
    folder = cache or cache_dir()
    try:
        return converted_mesh(source, "stl", folder)
    except ValueError as e:
        raise DataError(f"trimesh cannot convert this mesh ({e})", file=str(source)) from None
    except OSError as e:
        raise DataError(f"cannot write the converted mesh: {e.strerror}; the cache folder must be writable "
                        "(set XDG_CACHE_HOME to another folder)", file=str(folder)) from None
