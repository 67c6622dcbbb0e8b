"""The process that holds the rosbridge connection of `rosbridge://HOST:PORT` (rosbridge_robot).

Why a process of its own: roslibpy runs Twisted's reactor in a thread that decodes every
joint state (100 Hz, 17 joints) and frames every command while holding Python's interpreter
lock. In the loop's process that thread made `publish` slow and sometimes stall past the
loop's deadline (docs/live.md has the figures). Here it
shares no lock with the loop: the loop writes a fixed-size command frame to this process's
standard input (one non-blocking write) and reads the newest joint state from a shared
memory block (link_block), written under a sequence counter.

Topics (baxter_core_msgs, ../shared/ros/README.md): the command on
/robot/limb/<arm>/joint_command (JointCommand, mode 1 = position, the arm's seven joint
names) once per tick; the state from /robot/joint_states; the speed ratio and the command
timeout (latched) on /robot/limb/<arm>/set_speed_ratio and .../joint_command_timeout; the
robot enabled on /robot/set_super_enable; the gripper on
/robot/end_effector/<arm>_gripper/command (EndEffectorCommand "go", position 0 closed ..
100 open), sent when it switches. On close (or when the loop's process is gone: its end of
the pipe closes) the last command is sent once more and nothing after it: the robot holds
that position (its command timeout ends position mode), and it is never disabled, so the
arm does not drop.

Messages from the robot are untrusted: a joint state with the wrong shape, more than
MAX_JOINTS entries, or an arm position that is not a number within MAX_POSITION (NaN, an
infinity, a 400-digit integer, a string) is ignored and counted; the loop goes on.

Run by rosbridge_robot as `python -m afford.live.rosbridge_link HOST PORT ARM SEND SPEED
TIMEOUT CONNECT_WAIT STATE_WAIT BLOCK_FD`; not a user command.
"""

from __future__ import annotations

import json
import logging
import os
import signal
import sys
import threading
import time
from typing import Any

import numpy as np

from afford.live.link_block import CLOSE_FRAME, COMMAND, FRAME, LinkBlock, open_block
from afford.runtime.events import CLOSED

JOINTS = ("s0", "s1", "e0", "e1", "w0", "w1", "w2")
MAX_JOINTS = 64  # Baxter publishes 17 (head, torso, both arms and grippers)
# [rad] Baxter's joints travel within ±3.1 rad; a reading past that but within this bound is
# a state the loop's joint watch refuses by name, beyond it no joint angle at all
MAX_POSITION = 10.0
GRIPPER_ID = 65538  # Baxter's electric gripper; replaced by the id its state reports


class LinkFailed(Exception):
    """The connection could not be made; the message says what to check.

    Internal to the link process: its main catches it and hands the message to the loop
    through the shared block, so it never crosses into the loop's process.
    """


class _KeepLast(logging.Handler):
    """Twisted's and roslibpy's errors (a dropped socket, a failed send) become one line the
    link keeps, instead of tracebacks."""

    def __init__(self, link: RosbridgeLink):
        super().__init__(logging.ERROR)
        self.link = link

    def emit(self, record: logging.LogRecord) -> None:
        self.link.link_error = record.getMessage().strip().splitlines()[0][:200] if record.msg else ""


def _quiet(link: RosbridgeLink) -> None:
    for name in ("twisted", "roslibpy"):
        log = logging.getLogger(name)
        log.handlers = [h for h in log.handlers if not isinstance(h, _KeepLast)] + [_KeepLast(link)]
        log.propagate = False


def arm_positions(msg: Any, names: tuple[str, ...], cache: dict) -> np.ndarray | None:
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
        # compared before any float(): an int too large for a float compares exactly; NaN fails
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not -MAX_POSITION <= v <= MAX_POSITION:
            return None
        out[k] = v
    return out


class RosbridgeLink:
    """One arm of a Baxter through rosbridge, in this process; states go to `block`."""

    def __init__(self, block: LinkBlock, host: str, port: int, arm: str, *, send: bool, speed_ratio: float,
                 command_timeout: float, connect_timeout: float, state_wait: float):
        import roslibpy  # type: ignore[import-untyped]

        self._roslibpy = roslibpy
        self.block = block
        self.names = tuple(f"{arm}_{j}" for j in JOINTS)
        self.sending = send
        self.link_error = ""
        self._cache: dict = {}
        self._gripper_id = GRIPPER_ID
        self._closed_sent: bool | None = None
        self._seq = 0
        self._last_q: list[float] | None = None
        self._first = threading.Event()
        _quiet(self)
        self._ros = roslibpy.Ros(host=host, port=port)
        try:
            self._ros.run(timeout=connect_timeout)
        except Exception as e:
            self.shut()
            raise LinkFailed(f"cannot reach rosbridge ({e}); is rosbridge running on the robot's ROS "
                             "system at that address?") from None
        self._ros.on("close", self._on_close)
        topic = roslibpy.Topic
        self._state_topic = topic(self._ros, "/robot/joint_states", "sensor_msgs/JointState", queue_length=1)
        self._state_topic.subscribe(self._on_state)
        self._gripper_state = topic(self._ros, f"/robot/end_effector/{arm}_gripper/state",
                                    "baxter_core_msgs/EndEffectorState", queue_length=1, throttle_rate=1000)
        self._gripper_state.subscribe(self._on_gripper_state)
        if not self._first.wait(state_wait):
            self.shut()
            raise LinkFailed(f"no /robot/joint_states with the {arm} arm's joints ({', '.join(self.names)}) "
                             f"within {state_wait:.0f} s; is the robot up?")
        limb = f"/robot/limb/{arm}"
        # a short queue: rosbridge's publisher drops commands with queue_size 1 (docs/live.md);
        # 10 (0.1 s) absorbs its stalls without sending stale commands for long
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
        q = arm_positions(msg, self.names, self._cache)
        if q is None:
            self.block.count_bad()
            return
        self.block.write_state(q, time.monotonic())
        self._first.set()

    def _on_gripper_state(self, msg: Any) -> None:
        gid = msg.get("id") if isinstance(msg, dict) else None
        if isinstance(gid, int) and not isinstance(gid, bool) and 0 < gid < 2**32:
            self._gripper_id = gid

    def _on_close(self, *_: Any) -> None:
        self.block.set_lost("the rosbridge connection closed" + (f" ({self.link_error})" if self.link_error else ""))

    # -- commands, from the loop's frames -------------------------------------------------

    def _command(self, q: list[float]) -> None:
        self._cmd.publish(self._roslibpy.Message({"mode": 1, "command": q, "names": self.names}))

    def send(self, q: list[float], gripper: float) -> None:
        if not self.sending or self.block.lost:
            return
        self._last_q = q
        self._command(q)
        closed = gripper >= CLOSED
        if closed != self._closed_sent:
            self._closed_sent = closed
            self._seq += 1
            self._gripper.publish(self._roslibpy.Message({
                "id": self._gripper_id, "command": "go", "args": json.dumps({"position": 0.0 if closed else 100.0}),
                "sender": "afford", "sequence": self._seq}))

    def hold(self) -> None:
        """The last command once more, then nothing: the robot holds there."""
        if self.sending and not self.block.lost and self._last_q is not None:
            self._command(self._last_q)
            time.sleep(0.05)  # let the reactor put it on the wire before the socket closes

    def shut(self) -> None:
        try:
            self._ros.close()
        except Exception:
            pass


def serve(link: RosbridgeLink, fd: int) -> None:
    """Publish the loop's command frames until a close frame or the end of the pipe.

    Frames that queued up while this process was held up are stale but for the newest: only
    that one goes out (the robot interpolates towards the newest target anyway).
    """
    pending = b""
    while True:
        try:
            chunk = os.read(fd, 64 * FRAME.size)
        except InterruptedError:
            continue
        if not chunk:
            return  # the loop's process is gone
        pending += chunk
        whole = len(pending) - len(pending) % FRAME.size
        frames, pending = pending[:whole], pending[whole:]
        newest = None
        for k in range(0, whole, FRAME.size):
            frame = frames[k:k + FRAME.size]
            if frame == CLOSE_FRAME:
                if newest is not None:
                    link.send(*newest)
                return
            kind, *values = FRAME.unpack(frame)
            if kind == COMMAND:
                newest = (values[:7], values[7])
        if newest is not None:
            link.send(*newest)


def _below_the_loop() -> None:
    """One real-time priority under the loop's (inherited from it): the loop is never kept
    waiting by this process, which still comes before ordinary work."""
    try:
        if os.sched_getscheduler(0) == os.SCHED_FIFO:
            prio = os.sched_getparam(0).sched_priority
            if prio > 1:
                os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(prio - 1))
    except (AttributeError, OSError):
        pass


def main(argv: list[str]) -> int:
    host, port, arm, send, speed, timeout, connect_wait, state_wait, fd = argv
    block = open_block(int(fd))
    _below_the_loop()
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the loop's: it ends the session and closes
    try:
        link = RosbridgeLink(block, host, int(port), arm, send=send == "1", speed_ratio=float(speed),
                             command_timeout=float(timeout), connect_timeout=float(connect_wait),
                             state_wait=float(state_wait))
    except LinkFailed as e:
        block.set_failed(str(e))
        return 2
    except Exception as e:  # e.g. roslibpy missing: the loop's process reports it
        block.set_failed(f"the link failed to start: {type(e).__name__}: {e}")
        return 1
    block.set_ready()
    try:
        serve(link, sys.stdin.fileno())
        link.hold()
    finally:
        block.set_lost(block.lost or "closed")
        link.shut()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
