"""Reading operator recordings: `t,x,y,z,gripper` (base frame) or a skeleton (camera frame).

Rows that are malformed, non-finite, out of range or out of order are reported with their
line numbers (`Recording.bad`) and skipped; a file without a usable header or without any
good row is a DataError. A skeleton row whose joints give no torso frame (coincident
shoulders, neck on the torso) is reported and skipped the same way.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from afford.errors import DataError
from afford.runtime.sample_check import MAX_TIME, checked_sample
from afford.runtime.tracking import DEFAULT_MAPPING, BaseMapping, hand_in_base
from afford.untrusted.bounded_json import read_bounded

OPERATOR_COLUMNS = ("t", "x", "y", "z", "gripper")
JOINTS = ("ls", "rs", "neck", "torso", "lhand", "rhand")
SKELETON_COLUMNS = ("t",) + tuple(f"{j}_{a}" for j in JOINTS for a in "xyz")  # + gripper, optional
MAX_BYTES = 256 << 20  # a 30 Hz recording of hours stays far below
MAX_DURATION = 3600.0  # [s] replayed at most (360 000 ticks, a ~70 MB log); --max-duration raises it
MAX_SILENCE = 600.0  # [s] between good rows: longer is two recordings, not a tracking gap
MAX_CAMERA = 100.0  # [m] per axis of a skeleton joint in the camera frame


@dataclass(frozen=True, eq=False)
class Recording:
    """Good samples of a recording, and the rows skipped.

    Attributes:
        t: times [s] (N,), strictly increasing.
        x: the operator's reference in the robot base frame [m] (N, 3).
        gripper: 0 open .. 1 closed (N,).
        lines: the file line of each sample (N,).
        bad: (line, message) of each skipped row.
        source: the file it came from.
    """

    t: np.ndarray
    x: np.ndarray
    gripper: np.ndarray
    lines: np.ndarray
    bad: tuple[tuple[int, str], ...] = ()
    source: str = ""

    def __len__(self) -> int:
        return len(self.t)


def _text(path: str | Path) -> io.TextIOWrapper:
    """The file's text, read whole through the size cap (a link to /dev/zero, a FIFO: refused)."""
    data = read_bounded(path, MAX_BYTES)
    # decoded as it is read, so a row that is not UTF-8 is a bad row, not a bad file;
    # -sig: a spreadsheet's BOM is not part of "t"
    return io.TextIOWrapper(io.BytesIO(data), encoding="utf-8-sig", newline="")


def _header(data: io.TextIOWrapper) -> list[str]:
    """The first line's column names, the file left at its start."""
    try:
        line = data.readline(1 << 16)
    except UnicodeDecodeError:
        line = ""
    data.seek(0)
    return [h.strip() for h in line.split(",")]


def _rows(path: str | Path, data: io.TextIOWrapper, required: tuple[str, ...], optional: tuple[str, ...] = ()):
    """Yield (line, {column: text}) after checking the header has every required column."""
    with data as f:
        reader = csv.reader(f)
        try:
            header = next(reader, None)
        except (csv.Error, UnicodeDecodeError) as e:
            raise DataError(f"unreadable header ({e}); the first line must be " + ",".join(required), file=str(path),
                            line=1) from None
        if header is None:
            raise DataError("empty file: expected a header " + ",".join(required), file=str(path))
        header = [h.strip() for h in header]
        missing = [c for c in required if c not in header]
        if missing:
            raise DataError(f"header lacks column(s) {', '.join(missing)}; expected "
                            + ",".join(required), file=str(path), line=1)
        index = {c: header.index(c) for c in required + optional if c in header}
        while True:
            try:
                row = next(reader)
            except StopIteration:
                return
            except (csv.Error, UnicodeDecodeError) as e:
                yield reader.line_num, str(e)
                continue
            if not row or all(not c.strip() for c in row):
                continue
            if len(row) != len(header):
                yield reader.line_num, f"{len(row)} fields, the header has {len(header)}"
                continue
            yield reader.line_num, {c: row[i] for c, i in index.items()}


def _floats(fields: dict[str, str], names) -> list[float] | str:
    out = []
    for n in names:
        try:
            v = float(fields[n])
        except ValueError:
            return f"{n} is not a number ({fields[n].strip()[:20]!r})"
        if not math.isfinite(v):
            return f"{n} is not finite"
        out.append(v)
    return out


def _collect(path, data, required, convert, optional=()) -> Recording:
    ts: list[float] = []
    xs, gs, lines, bad = [], [], [], []
    for line, fields in _rows(path, data, required, optional):
        if isinstance(fields, str):
            bad.append((line, fields))
            continue
        got = convert(fields)
        if isinstance(got, str):
            bad.append((line, got))
            continue
        t, x, g = got
        sample = checked_sample(x, g)
        if t < 0:
            bad.append((line, f"t = {t} is negative"))
        elif t > MAX_TIME:
            bad.append((line, f"t = {t:g} is beyond {MAX_TIME:g} s"))
        elif ts and t <= ts[-1]:
            bad.append((line, f"t = {t} is not after the previous row's {ts[-1]}"))
        elif isinstance(sample, str):
            bad.append((line, sample))
        else:
            ts.append(t)
            xs.append(x)
            gs.append(g)
            lines.append(line)
    if not ts:
        raise DataError("no valid row" + (f" ({len(bad)} bad)" if bad else "")
                        + f"; give at least one row of {','.join(required)} under the header", file=str(path))
    return Recording(np.array(ts), np.array(xs, dtype=float).reshape(-1, 3), np.array(gs),
                     np.array(lines), tuple(bad), str(path))


def read_recording(path: str | Path, arm: str = "left", mapping: BaseMapping = DEFAULT_MAPPING) -> Recording:
    """An operator file or a skeleton file, told apart by the header (a skeleton has `ls_x`)."""
    data = _text(path)
    if "ls_x" in _header(data):
        return _skeleton(path, data, arm, mapping)
    return _operator(path, data)


def read_operator(path: str | Path) -> Recording:
    """An operator file: `t,x,y,z,gripper`, positions already in the robot base frame [m]."""
    return _operator(path, _text(path))


def _operator(path: str | Path, data: io.TextIOWrapper) -> Recording:
    def convert(fields):
        v = _floats(fields, OPERATOR_COLUMNS)
        return v if isinstance(v, str) else (v[0], v[1:4], v[4])
    return _collect(path, data, OPERATOR_COLUMNS, convert)


def read_skeleton(path: str | Path, arm: str = "left", mapping: BaseMapping = DEFAULT_MAPPING) -> Recording:
    """A skeleton file (camera frame [m]) -> the chosen hand in the robot base frame.

    Columns: t; ls_, rs_, neck_, torso_, lhand_, rhand_ each with x, y, z; and optionally
    gripper (0 open .. 1 closed, from the wearable interface; open when absent). The torso
    frame is estimated per row (PAPER.md §5); the hand of `arm` ("left": lhand) is expressed
    in it and mapped to the base by `mapping`.
    """
    return _skeleton(path, _text(path), arm, mapping)


def _skeleton(path: str | Path, data: io.TextIOWrapper, arm: str, mapping: BaseMapping) -> Recording:
    hand = "lhand" if arm == "left" else "rhand"
    names = [f"{j}_{a}" for j in ("ls", "rs", "neck", "torso", hand) for a in "xyz"]

    def convert(fields):
        v = _floats(fields, ["t", *names] + (["gripper"] if "gripper" in fields else []))
        if isinstance(v, str):
            return v
        far = next((k for k in range(1, 16) if abs(v[k]) > MAX_CAMERA), None)
        if far is not None:
            return f"{names[far - 1]} = {v[far]:g} m is beyond ±{MAX_CAMERA:g} m of the camera"
        if "gripper" not in fields:
            v.append(0.0)
        j = [v[1 + 3 * k: 4 + 3 * k] for k in range(5)]
        x = hand_in_base(j[0], j[1], j[2], j[3], j[4], mapping)
        if x is None:
            return "the skeleton gives no torso frame (shoulders or neck and torso coincide)"
        return v[0], x, v[-1]
    return _collect(path, data, SKELETON_COLUMNS, convert, optional=("gripper",))


@dataclass(frozen=True, eq=False)
class Stream:
    """A recording resampled to the control rate: per tick t, x, gripper, and valid (not a gap)."""

    t: np.ndarray
    x: np.ndarray
    gripper: np.ndarray
    valid: np.ndarray


def check_span(rec: Recording, max_duration: float = MAX_DURATION, max_silence: float = MAX_SILENCE,
               option: str | None = "--max-duration SECONDS") -> None:
    """DataError at the row that makes the recording longer than max_duration [s] or that
    comes more than max_silence [s] after the previous good row: replayed, either would be
    millions of ticks (and a log of gigabytes) for what is not one recording. `option`
    names the command's option that raises max_duration (None: it has none)."""
    if len(rec.t) == 0:
        return
    gaps = np.diff(rec.t)
    if len(gaps) and gaps.max() > max_silence:
        k = int(np.argmax(gaps)) + 1
        raise DataError(f"t = {rec.t[k]:g} comes {gaps[k - 1]:g} s after the previous good row; "
                        f"a recording may pause at most {max_silence:g} s (split it in two)",
                        file=rec.source or None, line=int(rec.lines[k]))
    span = rec.t[-1] - rec.t[0]
    if span > max_duration:
        k = int(np.searchsorted(rec.t, rec.t[0] + max_duration, side="right"))
        fix = f"raise it with {option}" if option else "split the recording"
        raise DataError(f"the recording spans {span:g} s; at most {max_duration:g} s are replayed "
                        f"(from this row on it is longer; {fix})",
                        file=rec.source or None, line=int(rec.lines[min(k, len(rec.t) - 1)]))


def resample(rec: Recording, dt: float = 0.01, max_gap: float = 0.1,
             max_duration: float = MAX_DURATION) -> Stream:
    """Ticks every dt from the first sample to the last (see check_span for the bounds).

    Positions are interpolated linearly between neighbouring samples (a replay may look one
    sample ahead; 30 Hz held as steps would make the reference jump every third tick); the
    gripper is held from the last sample (it is a switch). Where neighbouring good samples are
    more than `max_gap` [s] apart (dropped or skipped rows), the ticks between are invalid: a
    tracking gap, during which the robot holds.
    """
    check_span(rec, max_duration)
    n = int(math.floor((rec.t[-1] - rec.t[0]) / dt + 1e-9)) + 1
    t = rec.t[0] + dt * np.arange(n)
    i = np.clip(np.searchsorted(rec.t, t, side="right") - 1, 0, len(rec.t) - 1)
    j = np.minimum(i + 1, len(rec.t) - 1)
    span = rec.t[j] - rec.t[i]
    w = np.where(span > 0, (t - rec.t[i]) / np.where(span > 0, span, 1.0), 0.0)
    x = rec.x[i] + (rec.x[j] - rec.x[i]) * w[:, None]
    valid = span <= max_gap
    return Stream(t, x, rec.gripper[i].copy(), valid)
