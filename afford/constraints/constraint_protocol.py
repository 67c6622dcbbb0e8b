"""The common interface of the virtual fixtures (paper III-C): one class per kind.

A constraint is a value in the robot base frame [m]. It maps the operator's reference to the
constrained one (`apply`), says when the operator has left it (`left`), when the controlled
point is at its goal (`at_goal`), and can give linear rows `A p <= b` on the end-effector
position for the QP (`rows`). `placed` re-places it on an observed object pose and `shifted`
translates it (used to control a held object's point instead of the gripper).
"""

from __future__ import annotations

import math
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

ROTATION_TOL = 1e-6  # [1] max |RᵀR - I| of a matrix accepted as a rotation


@runtime_checkable
class Constraint(Protocol):
    """What the supervisor and the intention source need from a fixture."""

    # read-only: the fixtures are frozen values
    @property
    def node(self) -> str:
        """The graph node the fixture belongs to."""
        ...

    @property
    def label(self) -> str | None:
        """Its affordance label, if any."""
        ...

    @property
    def goal(self) -> np.ndarray:
        """The point the fixture leads to (grasp point, region centre) [m, base]."""
        ...

    def apply(self, x: np.ndarray) -> np.ndarray:
        """Constrained reference for the operator's reference x [m, base]."""
        ...

    def inside(self, x: np.ndarray) -> bool:
        """Whether x is where the fixture acts."""
        ...

    def left(self, x: np.ndarray) -> bool:
        """Whether x has left the fixture (the supervisor then leaves the state)."""
        ...

    def at_goal(self, x: np.ndarray, tol: float) -> bool:
        """Whether x is at the goal, within tol [m]."""
        ...

    def rows(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Linear rows (A (m,3), b (m,)) with A p <= b for the end-effector position p."""
        ...

    def placed(self, pose: np.ndarray) -> Constraint:
        """The same fixture on an object at `pose` (4x4, base <- object)."""
        ...

    def shifted(self, offset: np.ndarray) -> Constraint:
        """The same fixture translated by offset [m, base]."""
        ...


def vec3(v: Any, name: str = "vector") -> np.ndarray:
    """A finite float (3,) array, or ValueError."""
    a = np.asarray(v, dtype=float).reshape(-1)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be 3 finite numbers, got {v!r}")
    return a


def mat3(m: Any, name: str = "rotation") -> np.ndarray:
    """A (3,3) rotation matrix (orthonormal within ROTATION_TOL, det +1), or ValueError."""
    a = np.asarray(m, dtype=float)
    if a.shape != (3, 3) or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be a 3x3 matrix of finite numbers")
    if not np.allclose(a.T @ a, np.eye(3), atol=ROTATION_TOL) or np.linalg.det(a) < 0:
        raise ValueError(f"{name} is not a rotation matrix")
    return a


def complete_frame(axis: np.ndarray) -> np.ndarray:
    """A rotation whose third column is the unit `axis`; the first two any orthonormal pair.

    The funnel law is invariant to the x-y choice, so any deterministic completion serves.
    """
    z = axis / np.linalg.norm(axis)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = helper - (helper @ z) * z
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


def as_pose(pose: ArrayLike) -> np.ndarray:
    """A 4x4 pose from a 4x4 matrix or a position (3,) (identity rotation)."""
    a = np.asarray(pose, dtype=float)
    if a.shape == (3,):
        t = np.eye(4)
        t[:3, 3] = a
        return t
    if a.shape != (4, 4) or not np.all(np.isfinite(a)):
        raise ValueError("a pose is a position [x, y, z] or a 4x4 homogeneous matrix")
    return a


def norm3(v: np.ndarray) -> float:
    """|v| of a (3,) array without numpy's call overhead."""
    return math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
