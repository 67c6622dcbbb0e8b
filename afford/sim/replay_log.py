"""The simulation log: one CSV row per control tick (INTERFACES.md "Operator and log files").

Columns: t, state, ref_x..z (operator reference), cref_x..z (constrained reference), ee_x..z
(end effector after IK), q0..qN-1 (joint command: the arm's N joints, base to tool), intent, and beyond the contract: gripper,
event (this tick's events, `!` marking a refused one, `;`-separated), hold (1 when the tick
held the last command), err (|ee − cref| [m]), qd_max (largest joint speed [rad/s]),
qd_frac (largest joint speed over its limit), why (the events' reasons, in the order of
`event`) and probs (the intention source's probabilities, `lid=0.700;pot=0.100`, empty for a
source without them, such as the geometric default). Then, in this log only (the live session
log has the loop's columns there), world: each stateful object's state after the tick,
`lock=open;drawer=closed` (empty in a scene without stateful objects); observations and
declared effects both change it. With the physics (`simulate --physics`), then
obj.NAME.x, .y, .z [m] and .qx, .qy, .qz, .qw (orientation) of every free object, measured.
A non-finite number is never written.

The rows go to a hidden file beside the log, which replaces the log only when the replay
has finished (`commit`): a replay that fails or is interrupted leaves the earlier log at
that path as it was, never a half-written one.
"""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path

from afford.errors import AffordError, DataError
from afford.untrusted.file_failure import cannot_write

DEFAULT_JOINTS = 7  # the joint columns when the writer is not told the arm's (a seven-joint arm)


def log_columns(joints: int = DEFAULT_JOINTS) -> list[str]:
    """The columns shared by the simulate and the session log, for an arm of `joints` joints."""
    return (["t", "state", "ref_x", "ref_y", "ref_z", "cref_x", "cref_y", "cref_z", "ee_x", "ee_y", "ee_z"]
            + [f"q{i}" for i in range(joints)]
            + ["intent", "gripper", "event", "hold", "err", "qd_max", "qd_frac", "why", "probs"])


def _num(v: float, digits: int) -> str:
    if not math.isfinite(v):
        raise AffordError("internal: a non-finite value reached the log")
    return f"{v:.{digits}f}"


class LogWriter:
    """Writes log rows to a temporary file that `commit` moves to `path`; use as a context
    manager (a clean exit commits, an exception discards)."""

    def __init__(self, path: str | Path, extra_columns: Sequence[str] = (), joints: int = DEFAULT_JOINTS):
        self.path = Path(path)
        # through a symlink to its target; a device or FIFO (/dev/null) is written as it is:
        # replacing it with a regular file would take it away from everyone else
        dest = Path(os.path.realpath(self.path))
        self._dest = dest
        self._tmp: Path | None = None
        if not (dest.exists() and not dest.is_file()):
            self._tmp = dest.with_name(f".{dest.name}.{os.getpid()}.partial")
        try:
            dest.parent.mkdir(parents=True, exist_ok=True)
            self._f = (self._tmp or dest).open("w", newline="", encoding="utf-8")
        except OSError as e:
            raise DataError(cannot_write(e, "the log"), file=str(path)) from None
        self._w = csv.writer(self._f, lineterminator="\n")
        self._w.writerow([*log_columns(joints), "world", *extra_columns])  # world: this log only
        self.rows = 0

    def write(self, t: float, r, gripper: float, err: float, qd_max: float, qd_frac: float,
              probs: Mapping[str, float] | None = None,
              world: Mapping[str, str] | None = None, extra: Sequence[float] = ()) -> None:
        """One tick: r is the tick's StepResult; probs the intention probabilities, if any;
        world the stateful objects' states (Supervisor.object_states); extra the values of
        the extra columns."""
        row = [_num(t, 4), r.state]
        row += [_num(v, 6) for v in (*r.reference, *r.constrained, *r.ee, *r.q)]
        row += [r.intent or "", _num(gripper, 3), ";".join(str(e) for e in r.events),
                "1" if r.hold else "0", _num(err, 6), _num(qd_max, 4), _num(qd_frac, 4),
                ";".join(e.reason.replace(";", ",") for e in r.events),
                ";".join(f"{k}={min(1.0, max(0.0, v)):.3f}" for k, v in sorted((probs or {}).items())
                         if math.isfinite(v)),
                ";".join(f"{k}={v}" for k, v in sorted((world or {}).items()))]
        row += [_num(v, 6) for v in extra]
        self._w.writerow(row)
        self.rows += 1

    def commit(self) -> None:
        """Finish the file and put it in place of the log (atomically: a rename)."""
        try:
            self._f.close()
            if self._tmp is not None:
                os.replace(self._tmp, self._dest)
        except OSError as e:
            self.discard()
            raise DataError(cannot_write(e, "the log"), file=str(self.path)) from None

    def discard(self) -> None:
        """Drop the rows written; the log at `path` stays as it was."""
        self._f.close()
        if self._tmp is None:
            return
        try:
            self._tmp.unlink()
        except FileNotFoundError:
            pass

    def close(self) -> None:
        """`commit` (kept for callers that close a finished log)."""
        if not self._f.closed:
            self.commit()

    def __enter__(self) -> LogWriter:
        return self

    def __exit__(self, exc_type, *exc) -> None:
        if exc_type is None:
            self.commit()
        else:
            self.discard()
