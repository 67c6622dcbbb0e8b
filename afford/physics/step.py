"""The physics step: joint position commands at the control rate, physics at its own.

`PhysicsArm.step(q, gripper)` holds the command for one control period (e.g. 10 ms, five
2 ms physics steps), the fingers' target rate-limited to the robot's finger speed, and
returns what is measured: the arm joints, the tool position and every free object's pose.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from afford.physics.world import World


@dataclass(frozen=True)
class Measured:
    """What one control period ends with.

    Attributes:
        q: the arm joints [rad] (n,), in the robot description's order.
        fingers: the finger joints [m or rad].
        tool: the tool frame's position [m] (3,), base frame.
        poses: free object -> 4x4 pose (base <- object).
    """

    q: np.ndarray
    fingers: np.ndarray
    tool: np.ndarray
    poses: dict[str, np.ndarray]


class PhysicsArm:
    """A World's MuJoCo data, driven by joint position commands.

    Args:
        world: the compiled world.
        q0: the arm's starting joints [rad], its command until the first step; None: all 0
            until `reset` gives them.
        dt: the control period [s]: each `step` advances the physics by this much.
    """

    def __init__(self, world: World, q0: Any, dt: float = 0.01):
        import mujoco

        self._mj = mujoco
        self.world = world
        m = world.model
        self.model = m
        self.data = mujoco.MjData(m)
        self.substeps = max(1, int(round(dt / m.opt.timestep)))
        self.dt = self.substeps * m.opt.timestep
        jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in world.robot.arm_joints]
        self._arm_qpos = np.array([m.jnt_qposadr[j] for j in jid], dtype=int)
        fid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f) for f, _, _ in world.robot.fingers]
        self._finger_qpos = np.array([m.jnt_qposadr[j] for j in fid], dtype=int)  # none on a bare arm
        self._open = np.array([o for _, o, _ in world.robot.fingers], dtype=float)
        self._closed = np.array([c for _, _, c in world.robot.fingers], dtype=float)
        self._arm_act = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, j) for j in world.robot.arm_joints],
                                 dtype=int)
        self._finger_act = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, f)
                                     for f, _, _ in world.robot.fingers], dtype=int)
        self._tool = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "tool")
        self._bodies = {name: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"obj:{name}") for name in world.objects}
        self._free = {name: m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"obj:{name}")]
                      for name in world.objects}
        self._q0 = np.zeros(len(jid)) if q0 is None else np.asarray(q0, dtype=float).copy()
        self.reset()

    def reset(self, q0: Any = None) -> None:
        """Back to the model's initial state, the arm at q0 (given, else the first one) with its fingers open."""
        if q0 is not None:
            self._q0 = np.asarray(q0, dtype=float).copy()
        self._mj.mj_resetData(self.model, self.data)
        self.data.qpos[self._arm_qpos] = self._q0
        self.data.qpos[self._finger_qpos] = self._open
        self.data.ctrl[self._arm_act] = self._q0
        self.data.ctrl[self._finger_act] = self._open
        self._mj.mj_forward(self.model, self.data)

    def place(self, name: str, position: Any, yaw: float = 0.0) -> None:
        """Put a free object at `position` [m], turned by `yaw` [rad] about z, at rest."""
        a = self._free[name]
        half = 0.5 * float(yaw)
        self.data.qpos[a:a + 7] = [*np.asarray(position, dtype=float), np.cos(half), 0.0, 0.0, np.sin(half)]
        self.data.qvel[:] = 0.0
        self._mj.mj_forward(self.model, self.data)

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return float(self.data.time)

    def step(self, q: Any, gripper: float) -> Measured:
        """Hold the command `q` (arm joints [rad]) and `gripper` (0 open .. 1 closed) for one period."""
        g = min(1.0, max(0.0, float(gripper)))
        self.data.ctrl[self._arm_act] = np.asarray(q, dtype=float)
        target = self._open + g * (self._closed - self._open)
        h = self.model.opt.timestep
        limit = self.world.robot.finger_speed * h
        for _ in range(self.substeps):
            now = self.data.ctrl[self._finger_act]
            self.data.ctrl[self._finger_act] = now + np.clip(target - now, -limit, limit)
            self._mj.mj_step(self.model, self.data)
        return self.measure()

    def measure(self) -> Measured:
        """The measured state now (no step)."""
        d = self.data
        poses = {}
        for name, b in self._bodies.items():
            T = np.eye(4)
            T[:3, :3] = d.xmat[b].reshape(3, 3)
            T[:3, 3] = d.xpos[b]
            poses[name] = T
        return Measured(q=d.qpos[self._arm_qpos].copy(), fingers=d.qpos[self._finger_qpos].copy(),
                        tool=d.site_xpos[self._tool].copy(), poses=poses)
