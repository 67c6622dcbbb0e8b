"""What the live loop reads and drives: an operator input and its samples, a robot and its states.

The adapters (udp_input, replay_input, viewer_input, spacemouse_input; sim_robot,
rosbridge_robot) implement these; the factories that pick one from the command line live
in afford/cli/live_endpoints.py.
"""

from __future__ import annotations

from typing import NamedTuple, Protocol

import numpy as np


class Sample(NamedTuple):
    """The newest operator sample: hand (3,) [m, base], gripper 0..1, arrival [s, monotonic].

    A named tuple, not a dataclass: one is made every tick, and a frozen dataclass's
    construction costs the 100 Hz loop several times as much.
    """

    x: np.ndarray
    gripper: float
    received: float
    t: float = 0.0  # the source's own time stamp [s]


class OperatorInput(Protocol):
    """What the loop needs from an input."""

    description: str
    bad: int  # messages or rows refused so far
    last_problem: str  # why the last one was refused ("" when none was)

    def poll(self, now: float) -> Sample | None:
        """The newest good sample arrived by `now` (monotonic [s]), or None before the first."""
        ...

    @property
    def finished(self) -> bool:
        """True once no sample will ever come again (a replay's end)."""
        ...

    def close(self) -> None: ...


class RobotState(NamedTuple):
    """The arm's measured joint positions (n,) [rad or m] and when they arrived [s, monotonic]."""

    q: np.ndarray
    received: float


class Robot(Protocol):
    """What the loop needs from a robot."""

    description: str

    def read_state(self) -> RobotState | None:
        """The newest joint state, or None when none has come (or the link is down)."""
        ...

    def send(self, q: np.ndarray, gripper: float) -> None:
        """One joint position command (n,) [rad or m] and the gripper (0 open .. 1 closed)."""
        ...

    @property
    def connected(self) -> bool: ...

    def close(self) -> None:
        """End the session with the arm holding its last command."""
        ...
