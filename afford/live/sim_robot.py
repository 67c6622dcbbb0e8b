"""The kinematic `sim` robot of `afford run`: in joint position mode the command is the state."""

from __future__ import annotations

import time

import numpy as np

from afford.live.live_types import RobotState


class SimRobot:
    """The kinematic arm of `afford simulate`: in joint position mode the command is the state."""

    description = "sim"

    def __init__(self, q0: np.ndarray):
        self.q = np.array(q0, dtype=float)
        self.gripper = 0.0
        self.sent = 0

    def read_state(self) -> RobotState:
        return RobotState(self.q, time.monotonic())

    def send(self, q: np.ndarray, gripper: float) -> None:
        self.q = np.array(q, dtype=float)
        self.gripper = float(gripper)
        self.sent += 1

    @property
    def connected(self) -> bool:
        return True

    def close(self) -> None:
        pass
