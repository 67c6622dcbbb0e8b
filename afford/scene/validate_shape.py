"""An object's `shape`: box, cylinder, sphere or a mesh file inside the scene's folder."""

from __future__ import annotations

from typing import cast

from afford.scene.fields import Reader, describe
from afford.scene.model import Shape, Vec3
from afford.scene.spanned_tree import Node
from afford.untrusted.folder_path import inside_folder

SHAPE_FIELDS = ("kind", "size", "radius", "height", "file", "scale", "offset")
SHAPE_NEEDS = {"box": ("size",), "cylinder": ("radius", "height"), "sphere": ("radius",),
               "mesh": ("file",)}
MAX_SHAPE_FILE = 255


def read_shape(r: Reader, node: Node, where: str) -> Shape | None:
    """`shape: {kind, ...}`: box size; cylinder radius, height; sphere radius; mesh file, scale."""
    f = r.fields(node, f"{where}: shape", SHAPE_FIELDS, ("kind",))
    if f is None or "kind" not in f:
        return None
    kind = r.choice(f["kind"], f"{where}: shape.kind", tuple(SHAPE_NEEDS))
    if kind is None:
        return None
    ok = True
    for key in SHAPE_NEEDS[kind]:
        if key not in f:
            r.error(f["kind"].span, f"{where}: a {kind} shape needs '{key}'")
            ok = False
    allowed = set(SHAPE_NEEDS[kind]) | {"kind", "offset"} | ({"scale"} if kind == "mesh" else set())
    for key in f:
        if key not in allowed:
            r.error(f[key].span, f"{where}: a {kind} shape has no '{key}'; it takes "
                                 f"{', '.join(sorted(allowed - {'kind'}))}")
            ok = False
    size = r.vector(f["size"], f"{where}: shape.size", 3, "length") if "size" in f else None
    if size is not None and min(size) <= 0:
        r.error(f["size"].span, f"{where}: every shape.size must be greater than 0")
        size = None
    values: dict[str, float | None] = {}
    for key in ("radius", "height"):
        if key in f:
            v = r.number(f[key], f"{where}: shape.{key}", "length")
            if v is not None and v <= 0:
                r.error(f[key].span, f"{where}: shape.{key} must be greater than 0; found {v:g} m")
                v = None
            values[key] = v
    scale = r.number(f["scale"], f"{where}: shape.scale") if "scale" in f else 1.0
    if scale is not None and scale <= 0:
        r.error(f["scale"].span, f"{where}: shape.scale must be greater than 0")
        scale = None
    offset = r.vector(f["offset"], f"{where}: shape.offset", 3, "length") if "offset" in f \
        else (0.0, 0.0, 0.0)
    file = read_shape_file(r, f["file"], where) if "file" in f else None
    bad = (("size" in f and size is None) or None in values.values() or scale is None
           or offset is None or ("file" in f and file is None))
    if not ok or bad or scale is None:  # (`bad` holds scale is None: for mypy)
        return None
    # r.vector(.., 3) gives 3 numbers
    return Shape(kind=kind, size=cast("Vec3 | None", size), radius=values.get("radius"),
                 height=values.get("height"), file=file, scale=float(scale), offset=cast(Vec3, offset))


def read_shape_file(r: Reader, node: Node, where: str, field: str = "shape.file",
                    example: str = "meshes/pot.stl") -> str | None:
    """A file relative to the scene (a mesh, a URDF): no absolute path, no '..', no control characters."""
    v = node.value if node.kind == "scalar" else None
    if not isinstance(v, str) or not v or len(v) > MAX_SHAPE_FILE:
        r.error(node.span, f"{where}: {field} must be a file name of 1 to "
                           f"{MAX_SHAPE_FILE} characters; found {describe(node)}")
        return None
    if not inside_folder(v):
        r.error(node.span, f"{where}: {field} {v!r} must be a path inside the scene's "
                           f"folder, e.g. {example}")
        return None
    return v
