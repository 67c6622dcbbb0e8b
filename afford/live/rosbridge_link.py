"""The process that holds the rosbridge connection of `rosbridge://HOST:PORT` (rosbridge_robot).

Why a process of its own: roslibpy runs Twisted's reactor in a thread that decodes every
joint state (100 Hz, 17 joints) and frames every command while holding Python's interpreter
lock. In the loop's process that thread made `publish` slow and sometimes stall past the
loop's deadline (docs/live.md has the figures). Here it
shares no lock with the loop: the loop writes a fixed-size command frame to this process's
standard input (one non-blocking write) and reads the newest joint state from a shared
memory block (link_block), written under a sequence counter.

What it says to the robot is the arm's protocol: Baxter's own messages (baxter_protocol)
or ROS's usual controller topics (controller_protocol), as the robot's data file says
(ros_topics). On close (or when the loop's process is gone: its end of the pipe closes) the
last command is sent once more and nothing after it: the arm holds that position.

Messages from the robot are untrusted: a joint state with the wrong shape, more than
MAX_JOINTS entries, or an arm position that is not a number within MAX_POSITION (NaN, an
infinity, a 400-digit integer, a string) is ignored and counted; the loop goes on.

Run by rosbridge_robot as `python -m afford.live.rosbridge_link SETTINGS BLOCK_FD` (SETTINGS:
the JSON of `link_settings`); not a user command.
"""

from __future__ import annotations

import json
import logging
import os
import signal
import struct
import sys
import threading
import time
from typing import Any, Protocol

import numpy as np

from afford.live.link_block import COMMAND, LinkBlock, close_frame, command_frame, open_block
from afford.live.ros_topics import RosArm, protocol_of
from afford.runtime.events import CLOSED

MAX_JOINTS = 64  # Baxter publishes 17 (head, torso, both arms and grippers); a Panda 9
# [rad] Baxter's and the Panda's joints travel within ±3.1 rad, a UR's within ±6.3; a reading
# past a limit but within this bound is a state the loop's joint watch refuses by name,
# beyond it no joint angle at all
MAX_POSITION = 10.0


class LinkFailed(Exception):
    """The connection could not be made; the message says what to check.

    Internal to the link process: its main catches it and hands the message to the loop
    through the shared block, so it never crosses into the loop's process.
    """


class ArmProtocol(Protocol):
    """What the link says to one arm and hears from it (baxter_protocol, controller_protocol)."""

    names: tuple[str, ...]
    state_topic: str
    state_type: str

    def listen(self, topic: Any) -> None: ...

    def missing(self, wait: float) -> str: ...

    def advertise(self, topic: Any) -> None: ...

    def command(self, q: list[float]) -> None: ...

    def gripper(self, closed: bool) -> None: ...


def link_settings(host: str, port: int, arm: RosArm, *, send: bool, speed_ratio: float, command_timeout: float,
                  connect_timeout: float, state_wait: float, period: float) -> str:
    """The link process's settings, as its first argument."""
    return json.dumps({"host": host, "port": port, "arm": arm.to_json(), "send": send, "speed_ratio": speed_ratio,
                       "command_timeout": command_timeout, "connect_timeout": connect_timeout,
                       "state_wait": state_wait, "period": period})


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
    """One arm through rosbridge, in this process; states go to `block`."""

    def __init__(self, block: LinkBlock, host: str, port: int, protocol: ArmProtocol, *, send: bool,
                 connect_timeout: float, state_wait: float):
        import roslibpy  # type: ignore[import-untyped]

        self.block = block
        self.protocol = protocol
        self.names = protocol.names
        self.sending = send
        self.link_error = ""
        self._cache: dict = {}
        self._closed_sent: bool | None = None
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

        def topic(name: str, kind: str, **options: Any) -> Any:
            return roslibpy.Topic(self._ros, name, kind, **options)

        self._state_topic = topic(protocol.state_topic, protocol.state_type, queue_length=1)
        self._state_topic.subscribe(self._on_state)
        protocol.listen(topic)
        if not self._first.wait(state_wait):
            self.shut()
            raise LinkFailed(protocol.missing(state_wait))
        if send:
            protocol.advertise(topic)

    # -- callbacks, on roslibpy's thread --------------------------------------------------

    def _on_state(self, msg: Any) -> None:
        q = arm_positions(msg, self.names, self._cache)
        if q is None:
            self.block.count_bad()
            return
        self.block.write_state(q, time.monotonic())
        self._first.set()

    def _on_close(self, *_: Any) -> None:
        self.block.set_lost("the rosbridge connection closed" + (f" ({self.link_error})" if self.link_error else ""))

    # -- commands, from the loop's frames -------------------------------------------------

    def send(self, q: list[float], gripper: float) -> None:
        if not self.sending or self.block.lost:
            return
        self._last_q = q
        self.protocol.command(q)
        closed = gripper >= CLOSED
        if closed != self._closed_sent:
            self._closed_sent = closed
            self.protocol.gripper(closed)

    def hold(self) -> None:
        """The last command once more, then nothing: the robot holds there."""
        if self.sending and not self.block.lost and self._last_q is not None:
            self.protocol.command(self._last_q)
            time.sleep(0.05)  # let the reactor put it on the wire before the socket closes

    def shut(self) -> None:
        try:
            self._ros.close()
        except Exception:
            pass


def serve(link: RosbridgeLink, fd: int, frame: struct.Struct) -> None:
    """Publish the loop's command frames until a close frame or the end of the pipe.

    Frames that queued up while this process was held up are stale but for the newest: only
    that one goes out (the robot interpolates towards the newest target anyway).
    """
    pending, size, n = b"", frame.size, frame.size // 8 - 2
    closing = close_frame(n)
    while True:
        try:
            chunk = os.read(fd, 64 * size)
        except InterruptedError:
            continue
        if not chunk:
            return  # the loop's process is gone
        pending += chunk
        whole = len(pending) - len(pending) % size
        frames, pending = pending[:whole], pending[whole:]
        newest = None
        for k in range(0, whole, size):
            one = frames[k:k + size]
            if one == closing:
                if newest is not None:
                    link.send(*newest)
                return
            kind, *values = frame.unpack(one)
            if kind == COMMAND:
                newest = (values[:n], values[n])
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
    settings, fd = json.loads(argv[0]), int(argv[1])
    arm = RosArm.from_json(settings["arm"])
    block = open_block(fd, len(arm.joints))
    _below_the_loop()
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the loop's: it ends the session and closes
    try:
        protocol: ArmProtocol = protocol_of(arm, speed_ratio=settings["speed_ratio"], command_timeout=settings["command_timeout"],
                               period=settings["period"])
        link = RosbridgeLink(block, settings["host"], settings["port"], protocol, send=settings["send"],
                             connect_timeout=settings["connect_timeout"], state_wait=settings["state_wait"])
    except LinkFailed as e:
        block.set_failed(str(e))
        return 2
    except Exception as e:  # e.g. roslibpy missing: the loop's process reports it
        block.set_failed(f"the link failed to start: {type(e).__name__}: {e}")
        return 1
    block.set_ready()
    try:
        serve(link, sys.stdin.fileno(), command_frame(len(arm.joints)))
        link.hold()
    finally:
        block.set_lost(block.lost or "closed")
        link.shut()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
