"""The fixtures of a supervisor's states, placed on the objects' observed poses.

Each state with a fixture has one built from the spec (on the nominal pose of its node); an
observed pose of that node re-places it. Updates are all or nothing: a bad pose changes none.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from afford.constraints import Constraint, Funnel, from_spec
from afford.errors import InputError
from afford.runtime.sample_check import checked_poses
from afford.spec.supervisor_spec import SupervisorSpec


class PlacedFixtures:
    """State name -> its fixture on the current object poses; node id -> pose and position.

    Args:
        spec: the supervisor spec (its objects' nominal poses, its states' constraints).
        law: the funnel law, "paper" or "rim".
    """

    def __init__(self, spec: SupervisorSpec, law: str):
        self.nominal: dict[str, np.ndarray] = {}
        for o in spec.objects:
            pose = np.eye(4)
            pose[:3, :3] = np.asarray(o.get("rotation", np.eye(3)), dtype=float)
            pose[:3, 3] = np.asarray(o["position"], dtype=float)
            self.nominal[str(o["id"])] = pose
        self.base: dict[str, Constraint] = {
            name: from_spec(s.constraint, law=law)
            for name, s in spec.by_name.items() if s.constraint is not None
        }
        self.reset()

    def reset(self) -> None:
        """Nominal poses again; new dicts, so a view of the old positions keeps its values."""
        self.poses: dict[str, np.ndarray] = {k: v.copy() for k, v in self.nominal.items()}
        self.positions: dict[str, np.ndarray] = {k: v[:3, 3].copy() for k, v in self.poses.items()}
        self.placed: dict[str, Constraint] = dict(self.base)

    def get(self, state: str) -> Constraint | None:
        """The fixture of `state` as placed now, or None (a state without one)."""
        return self.placed.get(state)

    def update(self, poses: Mapping[str, Any]) -> None:
        """Observed poses (node id -> position (3,) or 4x4) replace the current ones.

        Raises InputError (nothing changed) on an unknown node or a bad pose.
        """
        checked = checked_poses(poses, self.poses)
        placed: dict[str, Constraint] = {}
        for node, a in checked.items():
            for name, c in self.base.items():
                if c.node == node:
                    try:
                        placed[name] = c.placed(a)
                    except (ValueError, ArithmeticError) as e:
                        raise InputError(f"pose of {node!r}: {e}") from None
        for node, a in checked.items():
            self.poses[node] = a
            self.positions[node] = a[:3, 3].copy()  # in place: Supervisor.objects is a view of it
        self.placed.update(placed)


def approach_axis(c: Constraint | None) -> np.ndarray | None:
    """Fingers along -axis in funnel states (PAPER.md §6), yaw left free; None (nominal) elsewhere."""
    return np.asarray(c.axis, dtype=float) if isinstance(c, Funnel) else None
