"""The memory the loop's process shares with its robot-link process, and the command frame.

The link process (rosbridge_link) writes the newest joint state under a sequence counter
(odd while it writes), so the loop reads it without a lock and without ever waiting on the
other process: it copies the state and keeps the copy only if the counter did not move.
It also writes the link's status (ready, failed, lost) with a line of text saying why.
Commands go the other way as fixed-size frames on a pipe.

On x86 stores are seen in program order, which the counter relies on; where they are not,
a torn read mixes two consecutive joint states (10 ms apart), which the loop tolerates.
"""

from __future__ import annotations

import mmap
import os
import struct
import tempfile

import numpy as np

from afford.robots import MAX_ARM_JOINTS

SIZE = 4096
SEQ, BAD, STATUS, LOST = 0, 1, 2, 3  # float indices; the state (received, q) follows at STATE_AT
STARTING, READY, FAILED = 0.0, 1.0, 2.0
STATE_AT = 32  # [bytes]
TEXT_AT, TEXT_MAX = 512, 1024  # [bytes] where the status line is (past the longest state), and its longest
COMMAND, CLOSE = 1.0, 2.0
READS = 1000  # tries before a read gives up (the writer holds the counter odd only while it copies)
_COUNTER = struct.Struct("<d")  # at byte 0


def command_frame(n: int) -> struct.Struct:
    """The command frame of an arm of `n` joints: kind, q0..q(n-1) [rad or m], gripper (0 open .. 1 closed)."""
    if not 0 < n <= MAX_ARM_JOINTS:
        raise ValueError(f"an arm has 1 to {MAX_ARM_JOINTS} joints, not {n}")
    return struct.Struct(f"<{n + 2}d")


def close_frame(n: int) -> bytes:
    """The frame that ends the link (it sends the last command once more)."""
    return command_frame(n).pack(CLOSE, *([0.0] * (n + 1)))


class LinkBlock:
    """The shared block of an arm of `n` joints, as either process sees it."""

    def __init__(self, buf: mmap.mmap, n: int):
        self.buf = buf
        self.n = n
        self.f = np.frombuffer(buf, dtype=np.float64, count=STATE_AT // 8)
        self._state = struct.Struct(f"<{n + 1}d")  # at STATE_AT: received, q0..q(n-1)
        command_frame(n)  # the same bound on n

    # -- the link's side ------------------------------------------------------------------

    def write_state(self, q: np.ndarray, received: float) -> None:
        buf = self.buf
        seq = _COUNTER.unpack_from(buf, 0)[0]
        _COUNTER.pack_into(buf, 0, seq + 1.0)  # odd: being written
        self._state.pack_into(buf, STATE_AT, received, *q)
        _COUNTER.pack_into(buf, 0, seq + 2.0)

    def count_bad(self) -> None:
        self.f[BAD] += 1.0

    def _text(self, text: str) -> None:
        raw = text.encode("utf-8", "replace")[:TEXT_MAX]
        self.buf[TEXT_AT:TEXT_AT + 2] = len(raw).to_bytes(2, "little")
        self.buf[TEXT_AT + 2:TEXT_AT + 2 + len(raw)] = raw

    def set_ready(self) -> None:
        self.f[STATUS] = READY

    def set_failed(self, why: str) -> None:
        self._text(why)
        self.f[STATUS] = FAILED

    def set_lost(self, why: str) -> None:
        if not self.f[LOST]:
            self._text(why)
            self.f[LOST] = 1.0

    # -- the loop's side ------------------------------------------------------------------

    def read_state(self) -> tuple[float, float, list[float]] | None:
        """(counter, received [s, monotonic], q) of the newest state, None before the first.

        The counter, the state and the counter again, as three reads in that order (one copy
        of all of it could read its parts in any order); struct, not numpy: each numpy call
        costs microseconds with the caches cold, as they are at a tick's start."""
        buf = self.buf
        for _ in range(READS):
            seq = _COUNTER.unpack_from(buf, 0)[0]
            if seq % 2.0:
                continue
            received, *q = self._state.unpack_from(buf, STATE_AT)
            if _COUNTER.unpack_from(buf, 0)[0] == seq:
                return None if seq == 0.0 else (seq, received, q)
        return None

    @property
    def status(self) -> float:
        return float(self.f[STATUS])

    @property
    def bad(self) -> int:
        return int(self.f[BAD])

    @property
    def lost(self) -> str:
        """Why the link is down ("" while it is up)."""
        return self.text() if self.f[LOST] else ""

    def text(self) -> str:
        n = min(int.from_bytes(self.buf[TEXT_AT:TEXT_AT + 2], "little"), TEXT_MAX)
        return bytes(self.buf[TEXT_AT + 2:TEXT_AT + 2 + n]).decode("utf-8", "replace")


def new_block(n: int) -> tuple[LinkBlock, int]:
    """A zeroed block for `n` joints and its file descriptor (to pass to the link process)."""
    if hasattr(os, "memfd_create"):
        fd = os.memfd_create("afford-link", 0)  # Linux: no file anywhere
    else:
        with tempfile.TemporaryFile() as tmp:  # elsewhere: an unlinked file, kept by its descriptor
            fd = os.dup(tmp.fileno())
    os.ftruncate(fd, SIZE)
    return LinkBlock(mmap.mmap(fd, SIZE), n), fd


def open_block(fd: int, n: int) -> LinkBlock:
    """The block of `fd` for `n` joints, in the link process."""
    return LinkBlock(mmap.mmap(fd, SIZE), n)
