"""The live session log: `afford simulate`'s log (one row per tick) plus the loop's own columns.

The first columns are exactly simulate's (afford/sim/replay_log.py, INTERFACES.md), so the
log replays wherever a simulate log does (`afford view --log`). The loop adds: wall (Unix
time of the tick [s]), late_us (wake-up after the scheduled start), tick_us (wake -> command
sent), input_age_ms, cmd_age_ms (scheduled start -> command sent), stale (1: no fresh
input, holding), sent (1: a command left for the robot; 0 under --dry-run) and miss
(1: the tick ended after its deadline). The live loop hands rows over in batches after
its commands have left (tick_audit) and flushes the file with each batch; written one row at
a time, the file is flushed every FLUSH_EVERY rows, so a crash or a kill loses at most the
last second. A log that cannot be written at the start (a full disk, /dev/full) is a
DataError; one that fails later (the disk fills) stops: `problem` says why and the session
goes on without it (the arm is not stopped for want of a log).
"""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path

from afford.errors import DataError
from afford.sim.replay_log import DEFAULT_JOINTS, log_columns
from afford.untrusted.file_failure import cannot_write

LOOP_COLUMNS = ("wall", "late_us", "tick_us", "input_age_ms", "cmd_age_ms", "stale", "sent", "miss")
FLUSH_EVERY = 100  # ticks: one second at 100 Hz
ROW_MAX = 4096  # [bytes] longer than any row (about 300)


def stale_reason(age: float) -> str:
    """Why a tick had no fresh input, from the age [s] of the newest sample (NaN or inf: none)."""
    return "no sample yet" if not math.isfinite(age) else f"no sample for {1e3 * age:.0f} ms"


def _f(v: float, digits: int) -> str:
    return f"{v:.{digits}f}" if math.isfinite(v) else ""  # an empty field: no value (no input yet)


class SessionLog:
    """Appends one row per tick; `close` flushes the rest."""

    def __init__(self, path: str | Path, joints: int = DEFAULT_JOINTS):
        self.path = Path(path)
        self.rows = 0
        self.problem = ""  # why the log stopped ("" while it is written)
        self.saved_to: float | None = None  # the session time [s] of the last row flushed to the file
        self._last_t: float | None = None
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._f = self.path.open("w", newline="", encoding="utf-8")
        except OSError as e:
            raise DataError(cannot_write(e, "the log"), file=str(path)) from None
        self._w = csv.writer(self._f, lineterminator="\n")
        try:
            self._w.writerow((*log_columns(joints), *LOOP_COLUMNS))
            self._f.flush()
        except OSError as e:
            self._stop(e)
            raise DataError(self.problem, file=str(path)) from None

    def _stop(self, err: OSError) -> None:
        """Give the log up: say why, close the file (the rows not yet flushed are lost) and cut
        the row the failed write left half-written, so that the log still reads as a table."""
        self.problem = cannot_write(err, "the log")
        try:
            self._f.close()  # closes the file even when its last flush fails
        except OSError:
            pass
        try:
            if self.path.is_file():  # not a device (/dev/full)
                with self.path.open("rb+") as f:
                    end = f.seek(0, os.SEEK_END)
                    f.seek(max(0, end - ROW_MAX))
                    tail = f.read()
                    f.truncate(end - len(tail) + tail.rfind(b"\n") + 1)
        except OSError:
            pass

    def write(self, t: float, r, gripper: float, err: float, qd_max: float, qd_frac: float,
              loop: tuple[float, float, float, float, float, bool, bool, bool]) -> None:
        """One tick: r is its StepResult; loop the LOOP_COLUMNS values (times in s)."""
        if self.problem:
            return
        wall, late, tick, age, cmd, stale, sent, miss = loop
        ref, cref, ee, q = r.reference, r.constrained, r.ee, r.q
        row = [f"{t:.4f}", r.state,
               *(f"{v:.6f}" for v in (ref[0], ref[1], ref[2], cref[0], cref[1], cref[2], ee[0], ee[1], ee[2])),
               *(f"{v:.6f}" for v in q),
               r.intent or "", f"{gripper:.3f}", ";".join(str(e) for e in r.events),
               "1" if r.hold else "0", f"{err:.6f}", f"{qd_max:.4f}", f"{qd_frac:.4f}",
               # why (a stale tick's hold is the loop's doing, not a bad sample); probs (not logged live)
               stale_reason(age) if stale else ";".join(e.reason.replace(";", ",") for e in r.events), "",
               f"{wall:.4f}", f"{late * 1e6:.0f}", f"{tick * 1e6:.0f}", _f(age * 1e3, 2),
               f"{cmd * 1e3:.3f}", "1" if stale else "0", "1" if sent else "0", "1" if miss else "0"]
        try:
            self._w.writerow(row)
            self.rows += 1
            self._last_t = t
            if self.rows % FLUSH_EVERY == 0:
                self._f.flush()
                self.saved_to = t
        except OSError as e:
            self._stop(e)

    def flush(self) -> None:
        """Push the rows written so far to the file."""
        if not self._f.closed:
            try:
                self._f.flush()
                self.saved_to = self._last_t
            except OSError as e:
                self._stop(e)

    def close(self) -> None:
        if not self._f.closed:
            try:
                self._f.close()
                self.saved_to = self._last_t
            except OSError as e:
                self._stop(e)
