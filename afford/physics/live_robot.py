"""`afford run --robot mujoco`: the live loop's robot in the physics world.

Each command (100 Hz) advances the physics by one control period (500 Hz inside), so the
simulated arm runs in step with the loop; the measured joints are its state, and once a
supervisor is attached the measured object poses go to it (`update_poses`) as they do in
`afford simulate --physics`.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from afford.errors import InputError
from afford.live.live_types import RobotState
from afford.physics.from_scene import physics_for


class MujocoRobot:
    """A Robot (afford.live.live_types) whose arm and objects are simulated in MuJoCo."""

    description = "mujoco"

    def __init__(self, scene: Path | None, arm: str, q0: np.ndarray, dt: float = 0.01):
        if scene is None:
            raise InputError("--robot mujoco needs the scene file, which has the objects' shapes")
        self.world = physics_for(Path(scene), arm, dt)
        self.world.arm.reset(q0)
        self.supervisor: Any = None
        self.sent = 0

    def attach(self, supervisor: Any) -> None:
        """From now on the measured object poses go to `supervisor` after each command."""
        self.supervisor = supervisor
        self.world.start(supervisor)

    def read_state(self) -> RobotState:
        return RobotState(self.world.arm.measure().q, time.monotonic())

    def send(self, q: np.ndarray, gripper: float) -> None:
        if self.supervisor is not None:
            self.world.tick(self.supervisor, q, gripper)
        else:
            self.world.arm.step(q, gripper)
        self.sent += 1

    @property
    def connected(self) -> bool:
        return True

    def close(self) -> None:
        pass  # the physics stops with the last command held
