"""The physics in the replay loop: each tick's joint command drives the world, and the measured
object poses go back to the supervisor (`update_poses`), so fixtures follow where things are."""

from __future__ import annotations

from typing import Any

import numpy as np

from afford.physics.step import Measured, PhysicsArm

MOVED = 1e-4  # [m]: a pose that moved less since it was last given is not given again
POSE_FIELDS = ("x", "y", "z", "qx", "qy", "qz", "qw")  # position [m], orientation (x, y, z, w)


class MeasuredWorld:
    """Steps a PhysicsArm after each supervisor tick and reports the poses it measured."""

    def __init__(self, arm: PhysicsArm):
        self.arm = arm
        self.columns = [f"obj.{name}.{f}" for name in arm.world.objects for f in POSE_FIELDS]
        self.last: Measured | None = None
        self._sent: dict[str, np.ndarray] = {}
        self._nodes: dict[str, list[str]] = {}

    def start(self, sup: Any) -> None:
        """The arm at the supervisor's joints, objects where the scene puts them."""
        self.arm.reset(sup.q)
        self._sent = {}
        self._nodes = nodes_of(self.arm.world.objects, sup.objects)
        self.last = self.arm.measure()

    def tick(self, sup: Any, q: Any, gripper: float) -> list[float]:
        """One control period of physics under command q; the moved poses given to `sup`.

        Returns the log's values, POSE_FIELDS for each free object in turn.
        """
        m = self.arm.step(q, gripper)
        self.last = m
        moved: dict[str, np.ndarray] = {}
        values: list[float] = []
        for name, T in m.poses.items():
            before = self._sent.get(name)
            if before is None or np.abs(T - before).max() > MOVED:
                for node in self._nodes[name]:
                    moved[node] = T
                self._sent[name] = T
            values += [*T[:3, 3], *_quaternion_xyzw(T[:3, :3])]
        if moved:
            sup.update_poses(moved)
        return values


def nodes_of(objects: Any, known: Any) -> dict[str, list[str]]:
    """Each physics object -> the supervisor's nodes it carries (itself and `NAME.state` nodes)."""
    return {name: [n for n in known if n == name or n.startswith(name + ".")] for name in objects}


def _quaternion_xyzw(R: np.ndarray) -> list[float]:
    import mujoco

    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R).ravel())
    return [float(q[1]), float(q[2]), float(q[3]), float(q[0])]
