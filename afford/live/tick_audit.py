"""The live loop's bookkeeping after each command: limit audit and session log, in batches.

Checking each command against the joint position and speed limits, and formatting its log
row, costs the 100 Hz loop more than its own input and robot work when done one tick at a
time (a dozen small numpy calls, forty numbers formatted, all with cold caches after the
sleep). A tick only keeps its result; every BATCH ticks (0.1 s) and at the end, the kept
ticks are checked together, vectorised, and handed to the log, so a crash loses at most
the last 0.1 s. The batch is small on purpose: a second's worth of rows is a burst of
formatting that a loaded machine could push past the next deadline; ten rows are done
well within a period, after the command has left. The commands themselves were already
checked by the supervisor's own limit check before they were sent: this is the count the
session reports, by the same rule (afford.command_limits).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from afford.command_limits import CommandLimits
from afford.live.session_log import SessionLog

LoopValues = tuple[float, float, float, float, float, bool, bool, bool]
BATCH = 10  # ticks checked and logged together


class TickAudit:
    """Counts limit violations of the commands and writes the log rows, a batch at a time."""

    def __init__(self, q0: np.ndarray, lower: np.ndarray, upper: np.ndarray, vmax: np.ndarray,
                 dt: float, writer: SessionLog | None = None, every: int = BATCH):
        self._q_prev = np.array(q0, dtype=float)
        self._limits = CommandLimits(lower, upper, vmax, dt)
        self._step_max = np.asarray(vmax, dtype=float) * dt
        self.dt = float(dt)
        self.writer = writer
        self.every = int(every)
        self.violations = 0
        self._kept: list[tuple[float, Any, float, LoopValues]] = []

    def add(self, t: float, r: Any, gripper: float, loop: LoopValues) -> None:
        """Keep one tick: r its StepResult, loop the session log's loop columns."""
        self._kept.append((t, r, gripper, loop))
        if len(self._kept) >= self.every:
            self.flush()

    def flush(self) -> None:
        """Check and log the ticks kept since the last flush."""
        if not self._kept:
            return
        q = np.array([k[1].q for k in self._kept], dtype=float)
        prev = np.vstack((self._q_prev, q[:-1]))
        dq = np.abs(q - prev)
        qd_frac = (dq / self._step_max).max(axis=1)
        self.violations += int(np.count_nonzero(self._limits.broken(q, self._q_prev)))
        if self.writer is not None:
            ee = np.array([k[1].ee for k in self._kept], dtype=float)
            cref = np.array([k[1].constrained for k in self._kept], dtype=float)
            err = np.linalg.norm(ee - cref, axis=1)
            qd_max = dq.max(axis=1) / self.dt
            for i, (t, r, gripper, loop) in enumerate(self._kept):
                self.writer.write(t, r, gripper, float(err[i]), float(qd_max[i]), float(qd_frac[i]), loop)
            self.writer.flush()
        self._q_prev = q[-1].copy()
        self._kept.clear()
