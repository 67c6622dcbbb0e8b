"""Reading a simulate log (INTERFACES.md "Operator and log files") into per-tick arrays.

The log is untrusted: its size and row count are bounded, every number must be finite, and
a bad row is reported as `FILE:LINE: what is wrong`. Optional columns (`event`, `why`,
`probs`, `gripper`, `world`) are read when present, so logs written before they existed (and
live session logs, which have no `world`) still load.
"""

from __future__ import annotations

import csv
import itertools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from afford.errors import DataError
from afford.robots import MAX_ARM_JOINTS
from afford.untrusted.file_failure import cannot_read

MAX_BYTES = 256 * 1024 * 1024  # a 100 Hz log of several hours
MAX_ROWS = 2_000_000
MAX_FIELD = 4096  # characters in one text cell (events, probabilities)
REQUIRED = ("t", "state", "ref_x", "ref_y", "ref_z", "cref_x", "cref_y", "cref_z",
            "ee_x", "ee_y", "ee_z", "q0")  # then q1, q2, ...: as many as the arm has joints


@dataclass(frozen=True, eq=False)
class LogTrack:
    """A simulate log as arrays, one row per control tick.

    Attributes:
        t: times [s] (n,); state: state names (n,); ref, cref, ee: (n, 3) [m, base].
        q: arm joints (n, N) [rad or m], the log's q0..qN-1; intent: intended target per tick ("" for none).
        gripper: (n,) 0 open .. 1 closed (zeros when the log lacks it).
        events: per tick, the events' texts (`!` marks a refused one); why their reasons.
        probs: per tick, {target: probability} (empty when the log has none).
        world: per tick, {stateful object: its state after the tick}; None when the log has
            no `world` column (World.frames then follows the declared effects of `done`).
        source: the file read.
    """

    t: np.ndarray
    state: tuple[str, ...]
    ref: np.ndarray
    cref: np.ndarray
    ee: np.ndarray
    q: np.ndarray
    intent: tuple[str, ...]
    gripper: np.ndarray
    events: tuple[tuple[str, ...], ...]
    why: tuple[tuple[str, ...], ...]
    probs: tuple[dict[str, float], ...]
    world: tuple[dict[str, str], ...] | None = None
    source: str = ""

    def __len__(self) -> int:
        return len(self.t)

    def index_at(self, t: float) -> int:
        """The last tick at or before time t (the first tick before the log starts)."""
        return max(0, int(np.searchsorted(self.t, t, side="right")) - 1)

    def states(self) -> list[str]:
        """The distinct states in the order the log first enters them."""
        return list(dict.fromkeys(self.state))


def parse_probs(text: str) -> dict[str, float]:
    """`lid=0.700;pot=0.100` -> {"lid": 0.7, "pot": 0.1}; raises ValueError on a bad pair."""
    out: dict[str, float] = {}
    for part in filter(None, text.split(";")):
        name, sep, value = part.partition("=")
        p = float(value)
        if not sep or not name or not (0.0 <= p <= 1.0):
            raise ValueError(f"bad probability {part!r}; expected NAME=P with P in [0, 1]")
        out[name] = p
    return out


def parse_world(text: str) -> dict[str, str]:
    """`drawer=open;lock=closed` -> {"drawer": "open", "lock": "closed"}; ValueError on a bad pair."""
    out: dict[str, str] = {}
    for part in filter(None, text.split(";")):
        name, sep, state = part.partition("=")
        if not sep or not name or not state:
            raise ValueError(f"bad object state {part!r}; expected OBJECT=STATE")
        out[name] = state
    return out


def read_log(path: str | Path) -> LogTrack:
    """Read a simulate log.

    Raises:
        DataError: unreadable, too large, a missing column, a bad or non-finite number, or
            times that go backwards (with the file and line).
    """
    p = Path(path)
    try:
        size = p.stat().st_size
    except OSError as e:
        raise DataError(cannot_read(e, "the log"), file=str(p)) from None
    if size > MAX_BYTES:
        raise DataError(f"the log is {size} bytes; at most {MAX_BYTES} are read", file=str(p))
    try:
        with p.open(newline="", encoding="utf-8") as f:
            return _parse(csv.reader(f), str(p))
    except UnicodeDecodeError:
        raise DataError("not a UTF-8 text file; a simulate log is a CSV", file=str(p)) from None
    except csv.Error as e:
        raise DataError(f"not a CSV file ({e})", file=str(p)) from None


def _parse(rows, src: str) -> LogTrack:
    header = next(rows, None)
    if header is None:
        raise DataError("the log is empty; expected a header line", file=src, line=1)
    col = {name.strip(): i for i, name in enumerate(header)}
    missing = [c for c in REQUIRED if c not in col]
    if missing:
        raise DataError(f"missing column(s) {', '.join(missing)}; is this an `afford simulate` log?",
                        file=src, line=1)
    joints = list(itertools.takewhile(lambda c: c in col, (f"q{i}" for i in range(MAX_ARM_JOINTS))))
    nums = [col[c] for c in REQUIRED if c not in ("state", "q0")] + [col[c] for c in joints]
    opt = {k: col.get(k) for k in ("intent", "gripper", "event", "why", "probs", "world")}
    values: list[list[float]] = []
    state, intent, events, why, probs, grip = [], [], [], [], [], []
    world: list[dict[str, str]] = []
    last_t = -math.inf
    for line, row in enumerate(rows, start=2):
        if not row:
            continue
        if len(values) >= MAX_ROWS:
            raise DataError(f"more than {MAX_ROWS} rows", file=src, line=line)
        if len(row) < len(header):
            raise DataError(f"{len(row)} fields; the header has {len(header)}", file=src, line=line)
        if any(len(cell) > MAX_FIELD for cell in row):
            raise DataError(f"a field longer than {MAX_FIELD} characters", file=src, line=line)
        try:
            v = [float(row[i]) for i in nums]
            g = float(row[opt["gripper"]]) if opt["gripper"] is not None else 0.0
            pr = parse_probs(row[opt["probs"]]) if opt["probs"] is not None else {}
        except ValueError as e:
            raise DataError(f"a bad number ({e})", file=src, line=line) from None
        try:
            world.append(parse_world(row[opt["world"]]) if opt["world"] is not None else {})
        except ValueError as e:
            raise DataError(f"the world column: {e}", file=src, line=line) from None
        if not all(math.isfinite(x) for x in v) or not math.isfinite(g):
            raise DataError("a non-finite number; the log holds finite values only",
                            file=src, line=line)
        if v[0] < last_t:
            raise DataError(f"time {v[0]} goes back (previous {last_t})", file=src, line=line)
        last_t = v[0]
        values.append(v)
        state.append(row[col["state"]])
        intent.append(row[opt["intent"]] if opt["intent"] is not None else "")
        grip.append(g)
        probs.append(pr)
        events.append(_split(row, opt["event"]))
        why.append(_split(row, opt["why"]))
    if not values:
        raise DataError("the log has a header and no rows", file=src, line=2)
    a = np.asarray(values, dtype=float)
    return LogTrack(t=a[:, 0], state=tuple(state), ref=a[:, 1:4], cref=a[:, 4:7],
                    ee=a[:, 7:10], q=a[:, 10:], intent=tuple(intent),
                    gripper=np.asarray(grip), events=tuple(events), why=tuple(why),
                    probs=tuple(probs), world=tuple(world) if opt["world"] is not None else None,
                    source=src)


def _split(row: list[str], i: int | None) -> tuple[str, ...]:
    return tuple(filter(None, row[i].split(";"))) if i is not None else ()
