"""The live session log: `afford simulate`'s log (one row per tick) plus the loop's own columns.

The first columns are exactly simulate's (afford/sim/replay_log.py, INTERFACES.md), so the
log replays wherever a simulate log does (`afford view --log`). The loop adds: wall (Unix
time of the tick [s]), late_us (wake-up after the scheduled start), tick_us (wake -> command
sent), input_age_ms, cmd_age_ms (scheduled start -> command sent), stale (1: no fresh
input, holding), sent (1: a command left for the robot; 0 under --dry-run) and miss
(1: the tick ended after its deadline). The live loop hands rows over in batches after
its commands have left (tick_audit) and flushes the file with each batch; written one row at
a time, the file is flushed every FLUSH_EVERY rows, so a crash or a kill loses at most the
last second.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

from afford.errors import DataError
from afford.sim.replay_log import COLUMNS
from afford.untrusted.file_failure import cannot_write

LOOP_COLUMNS = ("wall", "late_us", "tick_us", "input_age_ms", "cmd_age_ms", "stale", "sent", "miss")
FLUSH_EVERY = 100  # ticks: one second at 100 Hz


def _f(v: float, digits: int) -> str:
    return f"{v:.{digits}f}" if math.isfinite(v) else ""  # an empty field: no value (no input yet)


class SessionLog:
    """Appends one row per tick; `close` flushes the rest."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._f = self.path.open("w", newline="", encoding="utf-8")
        except OSError as e:
            raise DataError(cannot_write(e, "the log"), file=str(path)) from None
        self._w = csv.writer(self._f, lineterminator="\n")
        self._w.writerow((*COLUMNS, *LOOP_COLUMNS))
        self._f.flush()
        self.rows = 0

    def write(self, t: float, r, gripper: float, err: float, qd_max: float, qd_frac: float,
              loop: tuple[float, float, float, float, float, bool, bool, bool]) -> None:
        """One tick: r is its StepResult; loop the LOOP_COLUMNS values (times in s)."""
        wall, late, tick, age, cmd, stale, sent, miss = loop
        ref, cref, ee, q = r.reference, r.constrained, r.ee, r.q
        row = [f"{t:.4f}", r.state,
               *(f"{v:.6f}" for v in (ref[0], ref[1], ref[2], cref[0], cref[1], cref[2], ee[0], ee[1], ee[2])),
               *(f"{v:.6f}" for v in q),
               r.intent or "", f"{gripper:.3f}", ";".join(str(e) for e in r.events),
               "1" if r.hold else "0", f"{err:.6f}", f"{qd_max:.4f}", f"{qd_frac:.4f}",
               ";".join(e.reason.replace(";", ",") for e in r.events), "",  # why; probs (not logged live)
               f"{wall:.4f}", f"{late * 1e6:.0f}", f"{tick * 1e6:.0f}", _f(age * 1e3, 2),
               f"{cmd * 1e3:.3f}", "1" if stale else "0", "1" if sent else "0", "1" if miss else "0"]
        self._w.writerow(row)
        self.rows += 1
        if self.rows % FLUSH_EVERY == 0:
            self._f.flush()

    def flush(self) -> None:
        """Push the rows written so far to the file."""
        if not self._f.closed:
            self._f.flush()

    def close(self) -> None:
        if not self._f.closed:
            self._f.close()
