"""The robot side of the live loop: one interface, the kinematic `sim` robot, the factory.

A Robot gives the arm's measured joints (`read_state`), takes one joint position command
per tick (`send`) and, on `close`, leaves the arm holding where it was last commanded.
"""

from __future__ import annotations

import time
from typing import Any, NamedTuple, Protocol

import numpy as np

from afford.errors import InputError

ROBOTS_HELP = "sim, mujoco or rosbridge://HOST:PORT"


class RobotState(NamedTuple):
    """The arm's measured joint positions (7,) [rad] and when they arrived [s, monotonic]."""

    q: np.ndarray
    received: float


class Robot(Protocol):
    """What the loop needs from a robot."""

    description: str

    def read_state(self) -> RobotState | None:
        """The newest joint state, or None when none has come (or the link is down)."""
        ...

    def send(self, q: np.ndarray, gripper: float) -> None:
        """One joint position command (7,) [rad] and the gripper (0 open .. 1 closed)."""
        ...

    @property
    def connected(self) -> bool: ...

    def close(self) -> None:
        """End the session with the arm holding its last command."""
        ...


class SimRobot:
    """The kinematic Baxter of `afford simulate`: in joint position mode the command is the state."""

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


def open_robot(spec: str, arm: str, q_start: np.ndarray, *, send: bool = True,
               speed_ratio: float = 0.3, command_timeout: float = 0.2,
               connect_timeout: float = 5.0, scene: Any = None) -> Robot:
    """The robot that `spec` names, connected and (unless `send` is False) enabled.

    `q_start` is the sim and mujoco robots' start pose; a real robot starts where it is.
    `scene`: the scene file, which the mujoco robot builds its world from.
    """
    if spec == "sim":
        return SimRobot(q_start)
    if spec == "mujoco":
        from afford.physics.live_robot import MujocoRobot

        return MujocoRobot(scene, arm, q_start)
    if spec.startswith("rosbridge://"):
        from afford.live.rosbridge_robot import RosbridgeRobot, parse_rosbridge

        host, port = parse_rosbridge(spec)
        return RosbridgeRobot(host, port, arm, send=send, speed_ratio=speed_ratio,
                              command_timeout=command_timeout, connect_timeout=connect_timeout)
    raise InputError(f"--robot {spec!r}: unknown robot; give {ROBOTS_HELP}")
