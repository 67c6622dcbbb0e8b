"""`IKBackend`: what the run time needs from an inverse-kinematics solver.

`ArmIK` is the real one; a test or a simulator can hand the `Supervisor` any object with these
members (tests/test_runtime.py's point-mass `PointIK`, for one). The supervisor reads the
limits to check every command before it leaves, and calls `step` once per tick.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

Rows = tuple[ArrayLike, ArrayLike]  # (A (m, 3), b (m,)): keep A p <= b on the gripper position p


@runtime_checkable
class IKBackend(Protocol):
    """One arm's differential IK: limits, forward kinematics and one step per control tick."""

    @property
    def lower(self) -> np.ndarray:
        """Joint position lower limits [rad] (n,)."""
        ...

    @property
    def upper(self) -> np.ndarray:
        """Joint position upper limits [rad] (n,)."""
        ...

    @property
    def vmax(self) -> np.ndarray:
        """Joint speed limits [rad/s] (n,)."""
        ...

    @property
    def q_neutral(self) -> np.ndarray:
        """The start posture [rad] (n,) when the caller gives none."""
        ...

    def fk(self, q: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Tool position [m] (3,) and rotation (3, 3) in the base frame."""
        ...

    def step(self, q: ArrayLike, p_target: ArrayLike, R_target: ArrayLike | None = None,
             dt: float = 0.01, rows: Rows | None = None, axis: ArrayLike | None = None) -> np.ndarray:
        """The next joint command [rad] (n,) towards p_target (see `ArmIK.step`)."""
        ...
