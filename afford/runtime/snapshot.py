"""`Snapshot`: what a supervisor's last tick left, read-only, for explaining what it waits for."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afford.constraints import Constraint


@dataclass(frozen=True, eq=False)
class Snapshot:
    """The supervisor after its last tick (`Supervisor.snapshot()`); its arrays are read-only copies.

    Attributes:
        state: the current state.
        reference: the operator's reference of the last good sample [m, base].
        ee: the end effector's position at the last command [m, base].
        closed: whether the gripper was closed at the last good sample.
        intent: the target node intended at the last good sample, or None.
        constraint: the current state's fixture as applied, or None.
    """

    state: str
    reference: np.ndarray
    ee: np.ndarray
    closed: bool
    intent: str | None
    constraint: Constraint | None

    def __post_init__(self) -> None:
        for name in ("reference", "ee"):
            a = np.array(getattr(self, name), dtype=float)
            a.setflags(write=False)
            object.__setattr__(self, name, a)
