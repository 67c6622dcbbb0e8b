"""Drawing an object's optional `shape` (scene format: box, cylinder, sphere or a mesh file).

A shape is read from the scene model (`afford.scene.model.Shape`: kind, size, radius, height,
file, scale, offset, all in metres in the object frame). A mesh file is given relative to
the scene file; it is untrusted, so its size is bounded and a bad one is a DataError.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from afford.errors import DataError
from afford.untrusted.file_failure import cannot_read

MAX_MESH_BYTES = 64 * 1024 * 1024


def add_shape(scene: Any, name: str, shape: Any, base_dir: Path | None,
              color: tuple[int, int, int]) -> Any:
    """Add the shape's node under `name` (a child of the object's frame); returns its handle."""
    kind = getattr(shape, "kind", None)
    offset = tuple(getattr(shape, "offset", (0.0, 0.0, 0.0)))
    if kind == "box":
        return scene.add_box(name, color=color, dimensions=tuple(shape.size), position=offset,
                             opacity=0.9)
    if kind == "cylinder":
        return scene.add_cylinder(name, radius=shape.radius, height=shape.height, color=color,
                                  position=offset, opacity=0.9)
    if kind == "sphere":
        return scene.add_icosphere(name, radius=shape.radius, color=color, position=offset,
                                   opacity=0.9)
    if kind == "mesh":
        return scene.add_mesh_trimesh(name, load_mesh(shape.file, base_dir, shape.scale),
                                      position=offset)
    raise DataError(f"unknown shape kind {kind!r}; expected box, cylinder, sphere or mesh")


def load_mesh(file: str, base_dir: Path | None, scale: float = 1.0) -> Any:
    """A mesh file (STL, OBJ, PLY, GLB, DAE...) next to the scene, scaled."""
    import trimesh

    path = (base_dir or Path.cwd()) / file
    try:
        size = path.stat().st_size
    except OSError as e:
        raise DataError(cannot_read(e, "the shape's mesh"), file=str(path)) from None
    if size > MAX_MESH_BYTES:
        raise DataError(f"the mesh is {size} bytes; at most {MAX_MESH_BYTES} are read",
                        file=str(path))
    try:
        mesh = trimesh.load(str(path), force="mesh", process=False)
    except Exception as e:
        raise DataError(f"not a mesh trimesh can read ({type(e).__name__}: {e})",
                        file=str(path)) from None
    if scale != 1.0:
        mesh.apply_scale(scale)
    return mesh
