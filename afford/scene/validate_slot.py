"""Slots: a label, or a named slot with an approach funnel or a target region (and `becomes`)."""

from __future__ import annotations

import math

from afford.constraints.fixture_bounds import length_problem
from afford.scene.fields import Reader, describe
from afford.scene.model import DEFAULT_AXIS, DEFAULT_DEPTH, DEFAULT_POINT, DEFAULT_RADIUS, Funnel, Region, Slot
from afford.scene.spanned_tree import Node
from afford.scene.validate_pose import read_point

SLOT_FIELDS = ("name", "approach", "region", "becomes")
APPROACH_FIELDS = ("point", "axis", "radius", "depth")
REGION_FIELDS = ("center", "size")


def read_slot_list(r: Reader, node: Node, where: str) -> list[Slot] | None:
    if node.kind != "seq":
        r.error(node.span, f"{where}: slots must be a list of labels or {{name, approach|region}} mappings; found {describe(node)}")
        return None
    slots = [read_slot(r, item, where) for item in node.value]
    return None if any(s is None for s in slots) else slots  # type: ignore[return-value]


def read_slot(r: Reader, node: Node, where: str) -> Slot | None:
    if node.kind == "scalar":
        label = r.identifier(node, f"{where}: slot label")
        return Slot(label=label, span=node.span) if label else None
    f = r.fields(node, f"{where}: slot", SLOT_FIELDS, ("name",))
    if f is None:
        return None
    label = r.identifier(f["name"], f"{where}: slot name") if "name" in f else None
    if "approach" in f and "region" in f:
        r.error(f["region"].span, f"{where}: slot '{label}' has both 'approach' and 'region'; give at most one")
        return None
    approach = read_approach(r, f["approach"], f"{where}: slot '{label}'") if "approach" in f else None
    region = read_region(r, f["region"], f"{where}: slot '{label}'") if "region" in f else None
    becomes = r.identifier(f["becomes"], f"{where}: slot '{label}': becomes") if "becomes" in f else None
    if label is None or ("approach" in f and approach is None) or ("region" in f and region is None):
        return None
    if "becomes" in f and becomes is None:
        return None
    return Slot(label=label, approach=approach, region=region, span=f["name"].span,
                becomes=becomes, becomes_span=f["becomes"].span if "becomes" in f else None,
                fixture_span=next((f[k].span for k in ("approach", "region") if k in f), None))


def read_approach(r: Reader, node: Node, where: str) -> Funnel | None:
    if node.kind == "scalar" and node.value is None:
        return Funnel()
    f = r.fields(node, f"{where}: approach", APPROACH_FIELDS)
    if f is None:
        return None
    point = read_point(r, f, "point", f"{where}: approach.point", DEFAULT_POINT)
    axis = r.vector(f["axis"], f"{where}: approach.axis", 3) if "axis" in f else DEFAULT_AXIS
    if axis is not None:
        unit = unit_vector(axis)
        if unit is None:
            r.error(f["axis"].span, f"{where}: approach.axis has zero length; give the approach direction, e.g. [0, 0, 1]")
            axis = None
        elif abs(math.hypot(*axis) - 1.0) > 1e-12:  # a unit axis stays as written, so it reads back equal
            axis = unit
    radius = _positive(r, f, "radius", where, DEFAULT_RADIUS)
    depth = _positive(r, f, "depth", where, DEFAULT_DEPTH)
    if point is None or axis is None or radius is None or depth is None:
        return None
    return Funnel(point=point, axis=axis, radius=radius, depth=depth)  # type: ignore[arg-type]  # 3 numbers each


def _positive(r: Reader, f: dict[str, Node], key: str, where: str, default: float) -> float | None:
    if key not in f:
        return default
    v = r.number(f[key], f"{where}: approach.{key}", "length")
    if v is not None and v <= 0:
        r.error(f[key].span, f"{where}: approach.{key} must be greater than 0; found {v:g} m")
        return None
    problem = length_problem(v) if v is not None else None
    if problem:
        r.error(f[key].span, f"{where}: approach.{key} {problem}")
        return None
    return v


def read_region(r: Reader, node: Node, where: str) -> Region | None:
    f = r.fields(node, f"{where}: region", REGION_FIELDS, ("center", "size"))
    if f is None:
        return None
    center = read_point(r, f, "center", f"{where}: region.center", None)
    size = r.vector(f["size"], f"{where}: region.size", 3, "length") if "size" in f else None
    if size is not None and min(size) <= 0:
        r.error(f["size"].span, f"{where}: every region.size must be greater than 0; found [{', '.join(f'{s:g}' for s in size)}] m")
        size = None
    for i, edge in enumerate(size or ()):
        problem = length_problem(edge)
        if problem:
            r.error(f["size"].value[i].span, f"{where}: region.size[{i}] {problem}")
            size = None
            break
    if center is None or size is None:
        return None
    return Region(center=center, size=size)  # type: ignore[arg-type]  # r.vector(.., 3) gives 3 numbers


def unit_vector(v: tuple[float, ...]) -> tuple[float, ...] | None:
    """v / |v| without overflow or underflow (scaled by its largest part first); None if zero."""
    big = max(abs(x) for x in v)
    if big == 0:
        return None
    scaled = [x / big for x in v]
    norm = math.hypot(*scaled)
    return tuple(x / norm for x in scaled)
