"""The user's cache folder for afford: files that can be made again, kept to save time."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path
from typing import Any


def user_cache(*parts: str) -> Path:
    """`$XDG_CACHE_HOME/afford/...` (`~/.cache/afford/...` without it); not created here."""
    root = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return root.joinpath("afford", *parts)


def converted_mesh(source: Path, file_type: str, folder: Path | None = None, *, process: bool = True,
                   version: str = "") -> Path:
    """`source` converted by trimesh into `file_type` (``stl``, ``glb``), made once and kept in
    `folder` (the user's cache of meshes by default), keyed by the file's path, size, time
    and `version` (a new way of converting never reads an old file).

    Raises:
        OSError: the source cannot be read, or the folder cannot be written.
        ValueError: trimesh cannot read the source (its reason).
    """
    st = source.stat()
    key = hashlib.sha256(f"{version}|{source.resolve()}|{st.st_size}|{st.st_mtime_ns}".encode()).hexdigest()
    folder = user_cache("meshes") if folder is None else folder
    out = folder / f"{source.stem}-{key[:32]}.{file_type}"
    if out.is_file():
        return out
    import trimesh

    try:
        mesh: Any = trimesh.load(str(source), force="mesh", process=process)
    except Exception as e:  # whatever the format's reader raises
        raise ValueError(f"{type(e).__name__}: {e}") from None
    folder.mkdir(parents=True, exist_ok=True)
    partial = out.with_name(f".{out.name}.{os.getpid()}.partial")  # a reader never sees half a file
    partial.write_bytes(mesh.export(file_type=file_type))
    os.replace(partial, out)
    return out
