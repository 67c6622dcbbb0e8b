"""A slot's fixture resolved into the robot base frame, as the data a state carries."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from afford.scene.model import Funnel, Pose, Region

DECIMALS = 12  # generated numbers are rounded so their bytes do not hang on the last ulp


def clean(x: float) -> float:
    v = round(float(x), DECIMALS)
    return 0.0 if v == 0 else v  # no "-0.0" in generated files


def vec(v: Iterable[float] | np.ndarray) -> list[float]:
    return [clean(x) for x in v]


def mat(m: ArrayLike) -> list[list[float]]:
    return [vec(row) for row in np.asarray(m)]


def approach_frame(axis: np.ndarray) -> np.ndarray:
    """R_BA: columns x, y, z of an {Approach} frame whose z is `axis` (unit).

    The x-y completion is deterministic (the funnel law does not depend on it): x is the
    base axis least aligned with z, made orthogonal to it.
    """
    z = axis / np.linalg.norm(axis)
    e = np.eye(3)[int(np.argmin(np.abs(z)))]
    x = e - np.dot(e, z) * z
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    frame: np.ndarray = np.column_stack([x, y, z])
    return frame


def funnel_spec(node: str, label: str, funnel: Funnel, pose: Pose) -> dict[str, Any]:
    r_bo = pose.rotation()
    p = np.asarray(pose.position)
    point = p + r_bo @ np.asarray(funnel.point)
    axis = r_bo @ np.asarray(funnel.axis)
    axis /= np.linalg.norm(axis)
    return {
        "type": "funnel",
        "node": node,
        "label": label,
        "point": vec(point),
        "axis": vec(axis),
        "frame": mat(approach_frame(axis)),
        "radius": clean(funnel.radius),
        "depth": clean(funnel.depth),
        "local": {"point": vec(funnel.point), "axis": vec(funnel.axis)},
    }


def region_spec(node: str, label: str, region: Region, pose: Pose) -> dict[str, Any]:
    r_bo = pose.rotation()
    center = np.asarray(pose.position) + r_bo @ np.asarray(region.center)
    return {
        "type": "region",
        "node": node,
        "label": label,
        "center": vec(center),
        "rotation": mat(r_bo),
        "size": vec(region.size),
        "local": {"center": vec(region.center)},
    }


def constraint_spec(node: str, label: str, fixture: Funnel | Region, pose: Pose) -> dict[str, Any]:
    if isinstance(fixture, Region):
        return region_spec(node, label, fixture, pose)
    return funnel_spec(node, label, fixture, pose)
