"""What a compiled fixture dict (a state's `constraint` in supervisor.json) may hold.

The run time reads supervisor.json files it did not write, so every field is checked here
before a Funnel or Region is built from it: the right type, finite, within the bounds below.
The bounds are the ones a scene is validated with (afford.constraints.fixture_bounds), so
compile time and run time agree: a compiled file outside them did not come from a valid scene.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from afford.constraints import fixture_bounds
from afford.constraints.constraint_protocol import mat3
from afford.untrusted.describe import describe

# a base-frame point is an object position plus a rotated local offset, each within the scene's bound
MAX_COORDINATE = 4 * fixture_bounds.MAX_COORDINATE  # [m] |x|, |y|, |z| of any point
MIN_LENGTH = fixture_bounds.MIN_LENGTH  # [m] radius, depth, region edges
MAX_LENGTH = fixture_bounds.MAX_LENGTH  # [m]
# characters of a state name, node id or label: a scene allows 64-character names, and the
# longest state name, INTERACTION(held.state, target.state:label), joins five of them
MAX_TEXT = 1024

FUNNEL_FIELDS = {"type", "point", "axis", "radius", "depth", "frame", "node", "label", "local"}
REGION_FIELDS = {"type", "center", "size", "rotation", "node", "label", "local"}


def number(v: Any, what: str, lo: float = -math.inf, hi: float = math.inf) -> float:
    """A JSON number (not a bool) that is finite and within [lo, hi], or ValueError."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{what} must be a number; found {describe(v)}")
    try:
        f = float(v)
    except OverflowError:
        raise ValueError(f"{what} is too large") from None
    if not (math.isfinite(f) and lo <= f <= hi):
        raise ValueError(f"{what} must be a finite number in [{lo:g}, {hi:g}]; found {f:g}")
    return f


def point3(v: Any, what: str, bound: float = MAX_COORDINATE) -> list[float]:
    """Three numbers within ±bound [m], or ValueError."""
    if not isinstance(v, (list, tuple)) or len(v) != 3:
        raise ValueError(f"{what} must be a list of 3 numbers; found {describe(v)}")
    return [number(c, f"{what}[{i}]", -bound, bound) for i, c in enumerate(v)]


def rotation(v: Any, what: str) -> list[list[float]]:
    """A 3x3 rotation matrix (rows), or ValueError."""
    if not isinstance(v, (list, tuple)) or len(v) != 3:
        raise ValueError(f"{what} must be 3 rows of 3 numbers")
    rows = [point3(r, f"{what}[{i}]", 2.0) for i, r in enumerate(v)]
    mat3(np.array(rows), what)
    return rows


def text(v: Any, what: str, optional: bool = True, limit: int = MAX_TEXT) -> str | None:
    """A string of at most `limit` characters (or None when optional), or ValueError."""
    if v is None and optional:
        return None
    if not isinstance(v, str) or len(v) > limit:
        raise ValueError(f"{what} must be a string of at most {limit} characters; found {describe(v)}")
    return v


def check_constraint(d: Any, what: str = "constraint") -> None:
    """Check one compiled fixture dict; ValueError naming the field and what it must be."""
    if not isinstance(d, Mapping):
        raise ValueError(f"{what} must be an object or null; found {describe(d)}")
    kind = d.get("type")
    fields = FUNNEL_FIELDS if kind == "funnel" else REGION_FIELDS if kind == "region" else None
    if fields is None:
        raise ValueError(f"{what}.type must be 'funnel' or 'region'; found {describe(kind)}")
    unknown = sorted(str(k) for k in d if k not in fields)
    if unknown:
        raise ValueError(f"{what} has unknown field(s) {', '.join(unknown)[:200]}")
    text(d.get("node"), f"{what}.node")
    text(d.get("label"), f"{what}.label")
    local = d.get("local") or {}
    if not isinstance(local, Mapping):
        raise ValueError(f"{what}.local must be an object")
    if kind == "funnel":
        _need(d, ("point", "axis"), what)
        point3(d["point"], f"{what}.point")
        axis = point3(d["axis"], f"{what}.axis")
        if math.hypot(*axis) < 1e-9:
            raise ValueError(f"{what}.axis must not be zero")
        number(d.get("radius", 0.10), f"{what}.radius", MIN_LENGTH, MAX_LENGTH)
        number(d.get("depth", 0.40), f"{what}.depth", MIN_LENGTH, MAX_LENGTH)
        if d.get("frame") is not None:
            frame = rotation(d["frame"], f"{what}.frame")
            if not np.allclose(np.array(frame)[:, 2], np.array(axis) / math.hypot(*axis), atol=1e-6):
                raise ValueError(f"{what}.frame's third column must be the unit axis")
        _local(local, {"point": MAX_COORDINATE, "axis": MAX_COORDINATE}, what)
        if local.get("axis") is not None and math.hypot(*local["axis"]) < 1e-9:
            raise ValueError(f"{what}.local.axis must not be zero")
    else:
        _need(d, ("center", "size"), what)
        point3(d["center"], f"{what}.center")
        size = point3(d["size"], f"{what}.size", MAX_LENGTH)
        if min(size) < MIN_LENGTH:
            raise ValueError(f"{what}.size must be at least {MIN_LENGTH:g} m on every axis")
        if d.get("rotation") is not None:
            rotation(d["rotation"], f"{what}.rotation")
        _local(local, {"center": MAX_COORDINATE}, what)


def _need(d: Mapping[str, Any], keys: tuple[str, ...], what: str) -> None:
    missing = [k for k in keys if k not in d]
    if missing:
        raise ValueError(f"{what} lacks {', '.join(missing)}")


def _local(local: Mapping[str, Any], allowed: dict[str, float], what: str) -> None:
    for k, v in local.items():
        if k not in allowed:
            raise ValueError(f"{what}.local has unknown field {str(k)[:40]!r}")
        if v is not None:
            point3(v, f"{what}.local.{k}", allowed[k])
