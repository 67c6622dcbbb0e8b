"""Baxter's own messages (baxter_core_msgs, ../shared/ros/README.md), for the rosbridge link.

The command on /robot/limb/<arm>/joint_command (JointCommand, mode 1 = position, the arm's
seven joint names) once per tick; the state from /robot/joint_states; the speed ratio and
the command timeout (latched) on /robot/limb/<arm>/set_speed_ratio and
.../joint_command_timeout; the robot enabled on /robot/set_super_enable; the gripper on
/robot/end_effector/<arm>_gripper/command (EndEffectorCommand "go", position 0 closed ..
100 open), sent when it switches. The robot is never disabled, so the arm does not drop;
once commands stop, its command timeout ends position mode and it holds.
"""

from __future__ import annotations

import json
from typing import Any, Callable

GRIPPER_ID = 65538  # Baxter's electric gripper; replaced by the id its state reports

Topic = Callable[..., Any]  # (name, type, **options) -> a roslibpy Topic on the link's connection


class BaxterProtocol:
    """One arm of a Baxter: `names` its seven joints, `arm` "left" or "right"."""

    state_topic = "/robot/joint_states"
    state_type = "sensor_msgs/JointState"

    def __init__(self, arm: str, names: tuple[str, ...], *, speed_ratio: float, command_timeout: float):
        self.arm, self.names = arm, names
        self.speed_ratio, self.command_timeout = float(speed_ratio), float(command_timeout)
        self._limb = f"/robot/limb/{arm}"
        self._gripper_id = GRIPPER_ID
        self._seq = 0
        self._cmd: Any = None
        self._gripper: Any = None

    def listen(self, topic: Topic) -> None:
        """Subscribe to what the robot says besides its joints: the gripper's id."""
        state = topic(f"/robot/end_effector/{self.arm}_gripper/state", "baxter_core_msgs/EndEffectorState",
                      queue_length=1, throttle_rate=1000)
        state.subscribe(self._on_gripper_state)

    def missing(self, wait: float) -> str:
        """Why the link fails when no usable joint state came within `wait` [s]."""
        return (f"no {self.state_topic} with the {self.arm} arm's joints ({', '.join(self.names)}) "
                f"within {wait:.0f} s; is the robot up?")

    def advertise(self, topic: Topic) -> None:
        """Enable the robot, set its speed ratio and command timeout, and announce the commands."""
        self._latched(topic, "/robot/set_super_enable", "std_msgs/Bool", True)
        self._latched(topic, f"{self._limb}/set_speed_ratio", "std_msgs/Float64", self.speed_ratio)
        self._latched(topic, f"{self._limb}/joint_command_timeout", "std_msgs/Float64", self.command_timeout)
        # a short queue: rosbridge's publisher drops commands with queue_size 1 (docs/live.md);
        # 10 (0.1 s) absorbs its stalls without sending stale commands for long
        self._cmd = topic(f"{self._limb}/joint_command", "baxter_core_msgs/JointCommand", queue_size=10)
        self._gripper = topic(f"/robot/end_effector/{self.arm}_gripper/command", "baxter_core_msgs/EndEffectorCommand")
        self._cmd.advertise()
        self._gripper.advertise()

    @staticmethod
    def _latched(topic: Topic, name: str, kind: str, value: Any) -> None:
        t = topic(name, kind, latch=True)
        t.advertise()
        t.publish({"data": value})

    def _on_gripper_state(self, msg: Any) -> None:
        gid = msg.get("id") if isinstance(msg, dict) else None
        if isinstance(gid, int) and not isinstance(gid, bool) and 0 < gid < 2**32:
            self._gripper_id = gid

    def command(self, q: list[float]) -> None:
        self._cmd.publish({"mode": 1, "command": q, "names": self.names})

    def gripper(self, closed: bool) -> None:
        self._seq += 1
        self._gripper.publish({"id": self._gripper_id, "command": "go",
                               "args": json.dumps({"position": 0.0 if closed else 100.0}),
                               "sender": "afford", "sequence": self._seq})
