"""`rosbridge://HOST:PORT`: an arm reached through rosbridge with roslibpy (no ROS here).

Baxter's arms on Baxter's own messages, any other arm on ROS's usual controller topics
(ros_topics). The connection lives in a process of its own (rosbridge_link says why): this side writes one command frame per tick to that process's pipe
without ever blocking, and reads the newest joint state from the memory they share
(link_block). If the link process stalls, frames that do not fit the pipe are dropped and
counted (the robot's command timeout holds the arm); if it dies, its joint states stop and
the loop ends with "robot lost", saying why.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from afford.errors import InputError
from afford.live.endpoint import parse_endpoint
from afford.live.link_block import COMMAND, FAILED, READY, close_frame, command_frame, new_block
from afford.live.live_types import RobotState
from afford.live.ros_topics import RosArm
from afford.live.rosbridge_link import link_settings

STATE_WAIT = 5.0  # [s] for the first joint state
START_WAIT = 30.0  # [s] for the link process to import roslibpy (slow on a busy machine)
CLOSE_WAIT = 5.0  # [s] for the link process to send its last command and end


def parse_rosbridge(spec: str) -> tuple[str, int]:
    """``rosbridge://HOST:PORT`` -> (host, port)."""
    return parse_endpoint(spec, "rosbridge", "--robot", "127.0.0.1:9090")


class RosbridgeRobot:
    """One arm through rosbridge: `arm` a RosArm, or Baxter's "left" or "right". `send=False`
    (--dry-run) publishes nothing at all. `period` [s]: the loop's (a trajectory's point is
    that far ahead); `speed_ratio` and `command_timeout` are Baxter's settings."""

    def __init__(self, host: str, port: int, arm: str | RosArm, *, send: bool = True, speed_ratio: float = 0.3,
                 command_timeout: float = 0.2, connect_timeout: float = 5.0, state_wait: float = STATE_WAIT,
                 period: float = 0.01):
        self.description = f"rosbridge://{host}:{port}"
        self.ros_arm = arm if isinstance(arm, RosArm) else RosArm.of_default_robot(arm)
        self.arm = self.ros_arm.arm
        n = len(self.ros_arm.joints)
        self._frame, self._close_frame = command_frame(n), close_frame(n)
        self.sending = send
        # how fast the arm follows (the loop's joint watch): on its own messages at its speed ratio; a
        # controller tracks its commands, which the supervisor keeps within the speed limits
        self.speed_ratio = float(speed_ratio) if self.ros_arm.has_speed_ratio else 1.0
        self.dropped = 0  # command frames the link process had no room for
        self._closed = False
        self._seq = -1.0
        self._state: RobotState | None = None
        self._block, fd = new_block(n)
        self._errors = tempfile.TemporaryFile()  # noqa: SIM115 -- the link's stderr, open for its life
        args = [link_settings(host, port, self.ros_arm, send=send, speed_ratio=float(speed_ratio),
                              command_timeout=float(command_timeout), connect_timeout=float(connect_timeout),
                              state_wait=float(state_wait), period=float(period)), str(fd)]
        try:
            self._proc = subprocess.Popen([sys.executable, "-m", "afford.live.rosbridge_link", *args],
                                          stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=self._errors,
                                          pass_fds=(fd,), close_fds=True)
        finally:
            os.close(fd)
        assert self._proc.stdin is not None
        self._pipe = self._proc.stdin.fileno()
        os.set_blocking(self._pipe, False)  # a stalled link must never hold up the loop
        self._wait_ready(connect_timeout + state_wait + START_WAIT)

    def _wait_ready(self, limit: float) -> None:
        end = time.monotonic() + limit
        while self._block.status not in (READY, FAILED):
            if self._proc.poll() is not None or time.monotonic() > end:
                break
            time.sleep(0.01)
        if self._block.status == READY:
            return
        why = self._block.text() if self._block.status == FAILED else self._ended_why()
        self._shut()
        raise InputError(f"--robot {self.description}: {why}")

    def _ended_why(self) -> str:
        code = self._proc.poll()
        if code is None:
            return "the link process did not start in time"
        self._errors.seek(0)
        tail = self._errors.read()[-2000:].decode("utf-8", "replace").strip().splitlines()
        return f"the link process ended (exit {code})" + (f": {tail[-1][:200]}" if tail else "")

    # -- the Robot interface --------------------------------------------------------------

    def read_state(self) -> RobotState | None:
        if self._block.lost:
            return None
        got = self._block.read_state()
        if got is not None and got[0] != self._seq:
            self._seq = got[0]
            self._state = RobotState(np.array(got[2]), got[1])
        return self._state

    @property
    def lost(self) -> str:
        """Why the link is down, once it is ("" while it is up)."""
        why = self._block.lost
        if why or self._closed:
            return why or "closed"
        return self._ended_why() if self._proc.poll() is not None else ""

    @property
    def bad_states(self) -> int:
        return self._block.bad

    @property
    def connected(self) -> bool:
        return not self._closed and not self._block.lost

    def send(self, q: np.ndarray, gripper: float) -> None:
        if not self.sending or self._closed:
            return
        try:
            os.write(self._pipe, self._frame.pack(COMMAND, *q.tolist(), gripper))
        except (BlockingIOError, BrokenPipeError):
            self.dropped += 1

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        try:  # the link sends the last command once more and ends (at the pipe's end too)
            os.write(self._pipe, self._close_frame)
        except OSError:
            pass
        self._shut()

    def _shut(self) -> None:
        try:
            assert self._proc.stdin is not None
            self._proc.stdin.close()
        except OSError:
            pass
        try:
            self._proc.wait(timeout=CLOSE_WAIT)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()
        self._errors.close()
