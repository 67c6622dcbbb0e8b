"""`rosbridge://HOST:PORT`: a Baxter arm reached through rosbridge with roslibpy (no ROS here).

Topics (baxter_core_msgs, ../shared/ros/README.md): the command on
/robot/limb/<arm>/joint_command (JointCommand, mode 1 = position, the arm's seven joint
names) once per tick; the state from /robot/joint_states; the speed ratio and the command
timeout (latched) on /robot/limb/<arm>/set_speed_ratio and .../joint_command_timeout; the
robot enabled on /robot/set_super_enable; the gripper on
/robot/end_effector/<arm>_gripper/command (EndEffectorCommand "go", position 0 closed ..
100 open), sent when it switches. On close the last command is sent once more and nothing
after it: the robot holds that position (its command timeout ends position mode), and it
is never disabled, so the arm does not drop.

Messages from the robot are untrusted: a joint state with the wrong shape, non-finite
values or more than MAX_JOINTS entries is ignored (and counted).
"""

from __future__ import annotations

import json
import logging
import math
import threading
import time
from typing import Any

import numpy as np

from afford.errors import InputError
from afford.live.endpoint import parse_endpoint
from afford.live.robot_link import RobotState
from afford.runtime.events import CLOSED

JOINTS = ("s0", "s1", "e0", "e1", "w0", "w1", "w2")
MAX_JOINTS = 64  # Baxter publishes 17 (head, torso, both arms and grippers)
GRIPPER_ID = 65538  # Baxter's electric gripper; replaced by the id its state reports
STATE_WAIT = 5.0  # [s] for the first joint state


class _KeepLast(logging.Handler):
    """Twisted's and roslibpy's errors (a dropped socket, a failed send) become one line the
    robot keeps, instead of tracebacks on the operator's terminal."""

    def __init__(self, robot: RosbridgeRobot):
        super().__init__(logging.ERROR)
        self.robot = robot

    def emit(self, record: logging.LogRecord) -> None:
        self.robot.link_error = record.getMessage().strip().splitlines()[0][:200] if record.msg else ""


def _quiet(robot: RosbridgeRobot) -> None:
    for name in ("twisted", "roslibpy"):
        log = logging.getLogger(name)
        log.handlers = [h for h in log.handlers if not isinstance(h, _KeepLast)] + [_KeepLast(robot)]
        log.propagate = False


def parse_rosbridge(spec: str) -> tuple[str, int]:
    """``rosbridge://HOST:PORT`` -> (host, port)."""
    return parse_endpoint(spec, "rosbridge", "--robot", "127.0.0.1:9090")


def _arm_positions(msg: Any, names: tuple[str, ...], cache: dict) -> np.ndarray | None:
    """The positions of `names` in a sensor_msgs/JointState dict, or None if it is unusable."""
    if not isinstance(msg, dict):
        return None
    got, pos = msg.get("name"), msg.get("position")
    if not isinstance(got, list) or not isinstance(pos, list) or len(got) != len(pos) or len(got) > MAX_JOINTS:
        return None
    key = tuple(n if isinstance(n, str) else None for n in got)
    index = cache.get(key)
    if index is None:
        if not all(n in key for n in names):
            return None  # e.g. a message of the head alone
        index = cache[key] = [key.index(n) for n in names]
        if len(cache) > 16:  # the robot sends one or two layouts; a flood of others is noise
            cache.clear()
    out = np.empty(len(names))
    for k, i in enumerate(index):
        v = pos[i]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            return None
        out[k] = v
    return out


class RosbridgeRobot:
    """One arm of a Baxter through rosbridge. `send=False` (--dry-run) publishes nothing at all."""

    def __init__(self, host: str, port: int, arm: str, *, send: bool = True, speed_ratio: float = 0.3,
                 command_timeout: float = 0.2, connect_timeout: float = 5.0, state_wait: float = STATE_WAIT):
        import roslibpy  # type: ignore[import-untyped]

        self._roslibpy = roslibpy
        self.description = f"rosbridge://{host}:{port}"
        self.arm = arm
        self.names = tuple(f"{arm}_{j}" for j in JOINTS)
        self.sending = send
        self.bad_states = 0
        self.lost = ""  # why the link is down, once it is
        self.link_error = ""  # the last error the link's libraries logged
        self._state: RobotState | None = None
        self._cache: dict = {}
        self._gripper_id = GRIPPER_ID
        self._closed_sent: bool | None = None
        self._seq = 0
        self._last_q: np.ndarray | None = None
        self._first = threading.Event()
        _quiet(self)
        self._ros = roslibpy.Ros(host=host, port=port)
        try:
            self._ros.run(timeout=connect_timeout)
        except Exception as e:
            self._shut()
            raise InputError(f"--robot {self.description}: cannot reach rosbridge ({e}); is rosbridge "
                             "running on the robot's ROS system at that address?") from None
        self._ros.on("close", self._on_close)
        topic = roslibpy.Topic
        self._state_topic = topic(self._ros, "/robot/joint_states", "sensor_msgs/JointState", queue_length=1)
        self._state_topic.subscribe(self._on_state)
        self._gripper_state = topic(self._ros, f"/robot/end_effector/{arm}_gripper/state",
                                    "baxter_core_msgs/EndEffectorState", queue_length=1, throttle_rate=1000)
        self._gripper_state.subscribe(self._on_gripper_state)
        if not self._first.wait(state_wait):
            self._shut()
            raise InputError(f"--robot {self.description}: no /robot/joint_states with the {arm} arm's "
                             f"joints ({', '.join(self.names)}) within {state_wait:.0f} s; is the robot up?")
        limb = f"/robot/limb/{arm}"
        # a short queue: rosbridge's publisher dropped up to 18 % of the 100 Hz commands with
        # queue_size 1; 10 (0.1 s) absorbs its stalls without sending stale commands for long
        self._cmd = topic(self._ros, f"{limb}/joint_command", "baxter_core_msgs/JointCommand", queue_size=10)
        self._gripper = topic(self._ros, f"/robot/end_effector/{arm}_gripper/command",
                              "baxter_core_msgs/EndEffectorCommand")
        if send:
            self._latched(topic, "/robot/set_super_enable", "std_msgs/Bool", True)
            self._latched(topic, f"{limb}/set_speed_ratio", "std_msgs/Float64", float(speed_ratio))
            self._latched(topic, f"{limb}/joint_command_timeout", "std_msgs/Float64", float(command_timeout))
            self._cmd.advertise()
            self._gripper.advertise()

    def _latched(self, topic: Any, name: str, kind: str, value: Any) -> None:
        t = topic(self._ros, name, kind, latch=True)
        t.advertise()
        t.publish(self._roslibpy.Message({"data": value}))

    # -- callbacks, on roslibpy's thread --------------------------------------------------

    def _on_state(self, msg: Any) -> None:
        q = _arm_positions(msg, self.names, self._cache)
        if q is None:
            self.bad_states += 1
            return
        self._state = RobotState(q, time.monotonic())
        self._first.set()

    def _on_gripper_state(self, msg: Any) -> None:
        gid = msg.get("id") if isinstance(msg, dict) else None
        if isinstance(gid, int) and not isinstance(gid, bool) and 0 < gid < 2**32:
            self._gripper_id = gid

    def _on_close(self, *_: Any) -> None:
        self.lost = self.lost or "the rosbridge connection closed" + (f" ({self.link_error})" if self.link_error else "")

    # -- the Robot interface --------------------------------------------------------------

    def read_state(self) -> RobotState | None:
        return None if self.lost else self._state

    @property
    def connected(self) -> bool:
        return not self.lost and bool(self._ros.is_connected)

    def send(self, q: np.ndarray, gripper: float) -> None:
        if not self.sending or self.lost:
            return
        self._last_q = q
        self._cmd.publish(self._roslibpy.Message({"mode": 1, "command": q.tolist(), "names": self.names}))
        closed = gripper >= CLOSED
        if closed != self._closed_sent:
            self._closed_sent = closed
            self._seq += 1
            self._gripper.publish(self._roslibpy.Message({
                "id": self._gripper_id, "command": "go", "args": json.dumps({"position": 0.0 if closed else 100.0}),
                "sender": "afford", "sequence": self._seq}))

    def close(self) -> None:
        if self.sending and not self.lost and self._last_q is not None:
            self._cmd.publish(self._roslibpy.Message({"mode": 1, "command": self._last_q.tolist(),
                                                      "names": self.names}))
        self.lost = self.lost or "closed"
        self._shut()

    def _shut(self) -> None:
        try:
            self._ros.close()
        except Exception:
            pass
