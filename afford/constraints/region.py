"""The region lock of PAPER.md §3: the reference is held in a box (its nearest point).

The box is given in the base frame by its centre, its axes R_BO (the object's axes: the
scene format's regions are boxes aligned with their object's frame) and its size. The
operator has left the region when the reference is farther than `leave_margin` from the
box: the lock is rigid, so without such a margin it could never be left.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from afford.constraints.constraint_protocol import mat3, vec3
from afford.constraints.fixture_bounds import check_lengths

DEFAULT_LEAVE_MARGIN = 0.10  # [m]: as far as a default funnel's radius


@dataclass(frozen=True, eq=False)
class Region:
    """A box-shaped interaction region in the base frame.

    Attributes:
        center: box centre [m, base].
        rotation: R_BO, columns the box axes in base coordinates.
        size: full edge lengths [m], all > 0.
        node, label: the graph node and affordance label it belongs to.
        local_center: the centre in the object frame, to re-place the box.
        leave_margin: distance from the box beyond which the operator has left [m].
    """

    center: np.ndarray
    rotation: np.ndarray
    size: np.ndarray
    node: str = ""
    label: str | None = None
    local_center: np.ndarray | None = None
    leave_margin: float = DEFAULT_LEAVE_MARGIN
    _half: np.ndarray = field(init=False, repr=False)
    _rt: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", vec3(self.center, "region center"))
        object.__setattr__(self, "rotation", mat3(self.rotation, "region rotation"))
        size = vec3(self.size, "region size")
        check_lengths(size, "region size")  # the compiler's rule (fixture_bounds)
        object.__setattr__(self, "size", size)
        object.__setattr__(self, "_half", size / 2.0)
        object.__setattr__(self, "_rt", np.ascontiguousarray(self.rotation.T))

    @property
    def goal(self) -> np.ndarray:
        return self.center

    def local(self, x: np.ndarray) -> np.ndarray:
        """x in box coordinates, R_BOᵀ (x − center) [m]."""
        a: np.ndarray = self._rt @ (x - self.center)
        return a

    def apply(self, x: np.ndarray) -> np.ndarray:
        """The nearest point of the box to x (x itself when inside)."""
        a = self.local(x)
        nearest: np.ndarray = self.center + self.rotation @ np.clip(a, -self._half, self._half)
        return nearest

    def distance(self, x: np.ndarray) -> float:
        """Distance from x to the box [m] (0 inside)."""
        a = np.abs(self.local(x)) - self._half
        a = np.maximum(a, 0.0)
        return math.sqrt(float(a @ a))

    def inside(self, x: np.ndarray) -> bool:
        return bool(np.all(np.abs(self.local(x)) <= self._half))

    def left(self, x: np.ndarray) -> bool:
        return self.distance(x) > self.leave_margin

    def at_goal(self, x: np.ndarray, tol: float) -> bool:
        """Inside the box, grown by tol on every side."""
        return bool(np.all(np.abs(self.local(x)) <= self._half + tol))

    def rows(self, x: np.ndarray | None = None, margin: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Six rows holding the end effector in the box (grown by margin) [m]."""
        A = np.vstack([self._rt, -self._rt])
        c = self._rt @ self.center
        b = np.concatenate([c + self._half + margin, -c + self._half + margin])
        return A, b

    def placed(self, pose: np.ndarray) -> Region:
        if self.local_center is None:
            raise ValueError(f"region on {self.node!r} has no local centre to re-place it")
        rot, pos = pose[:3, :3], pose[:3, 3]
        return Region(rot @ self.local_center + pos, rot, self.size, node=self.node,
                      label=self.label, local_center=self.local_center,
                      leave_margin=self.leave_margin)

    def shifted(self, offset: np.ndarray) -> Region:
        return Region(self.center + offset, self.rotation, self.size, node=self.node,
                      label=self.label, local_center=self.local_center,
                      leave_margin=self.leave_margin)
