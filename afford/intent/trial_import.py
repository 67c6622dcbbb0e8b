"""Recordings in other layouts -> the dataset format of INTERFACES.md (`afford intent import`).

Input: a folder of CSV files, one per trial (or the files themselves), each with a header
and at least a time column, three position columns and a target column (names chosen with
`ImportSpec`; by default `t`, `x,y,z`, `target`), and one object table, a CSV with columns
`name,x,y,z` and, optionally, `trial`: a row whose `trial` names a trial file's stem places
that object for that trial only; a row with an empty or no `trial` places it for every
trial (a trial's own rows override those). Positions are scaled to metres by `units`, time
to seconds by `time_units` (the object table's by `object_units`, by default `units`).

Checks, each reported as `FILE:LINE: what is wrong; what would be right` (DataError):
a missing column, a number that is not one, time that does not increase, a trial whose
target column is empty or holds two names, a target that is not in the object table, an
object table with a repeated name (for one trial). Rows whose position cells are all empty
(tracking lost) are skipped and counted. Files are bounded like dataset files.
"""

from __future__ import annotations

import csv
import io
import math
from array import array
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from afford.errors import DataError
from afford.intent.dataset import (
    MAX_COORD,
    MAX_OBJECTS,
    MAX_SAMPLES,
    MAX_TRIAL_BYTES,
    MAX_TRIALS,
    Trial,
)
from afford.scene.limits import MAX_NAME_LENGTH
from afford.untrusted import read_text

UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}
TIME_UNITS = {"s": 1.0, "ms": 0.001}
# samples of all the trials of one import: they are held in memory together until the
# dataset is written
MAX_IMPORT_SAMPLES = 5_000_000


@dataclass(frozen=True)
class ImportSpec:
    """Which columns hold what, and the units."""

    time: str = "t"
    position: tuple[str, str, str] = ("x", "y", "z")
    target: str = "target"
    units: str = "m"
    time_units: str = "s"
    object_units: str | None = None  # of the object table; None: `units`


@dataclass
class ImportResult:
    trials: list[Trial]
    skipped_rows: int  # rows without a position (tracking lost)


def _csv_rows(path: Path) -> tuple[list[str], Iterator[tuple[int, list[str]]]]:
    """Header and the (line number, stripped cells) of each non-blank row, read as they come.

    The file is read through the size cap whatever it is (a link to /dev/zero or a FIFO is
    refused before any read); rows past MAX_SAMPLES are refused at their line.
    """
    reader = csv.reader(io.StringIO(read_text(path, MAX_TRIAL_BYTES)))
    try:
        header = [h.strip() for h in next(reader)]
    except StopIteration:
        raise DataError("empty file; expected a header line", file=str(path), line=1) from None
    except csv.Error as e:
        raise DataError(f"not CSV: {e}", file=str(path), line=1) from None

    def rows() -> Iterator[tuple[int, list[str]]]:
        n = 0
        try:
            for cells in reader:
                if "".join(cells).strip():
                    n += 1
                    if n > MAX_SAMPLES:
                        raise DataError(f"too many rows (> {MAX_SAMPLES}); one trial per file",
                                        file=str(path), line=reader.line_num)
                    yield reader.line_num, list(map(str.strip, cells))
        except csv.Error as e:
            raise DataError(f"not CSV: {e}", file=str(path), line=reader.line_num) from None
    return header, rows()


def _columns(header: list[str], names, path: Path) -> list[int]:
    missing = [n for n in names if n not in header]
    if missing:
        raise DataError(f"no column {', '.join(map(repr, missing))}; the header has {', '.join(header[:12])} "
                        "(choose columns with --time, --position, --target)", file=str(path), line=1)
    return [header.index(n) for n in names]


def _number(cells: list[str], i: int, path: Path, line: int, what: str) -> float:
    cell = cells[i] if i < len(cells) else ""
    try:
        v = float(cell)
    except ValueError:
        raise DataError(f"{what} {cell[:40]!r} is not a number; expected a decimal number", file=str(path), line=line, col=i + 1) from None
    if not math.isfinite(v):
        raise DataError(f"{what} {cell[:40]!r} is not finite", file=str(path), line=line, col=i + 1)
    return v


def read_object_table(path: Path, scale: float) -> dict[str, dict[str, np.ndarray]]:
    """{trial stem or "": {name: position [m]}} from the object table; with its goal columns
    (`goal_x, goal_y, goal_z`, a row's cells empty for an object without a goal), each value
    is (2, 3): the position, then the goal (NaN where none is given)."""
    header, rows = _csv_rows(path)
    cols = _columns(header, ("name", "x", "y", "z"), path)
    tcol = header.index("trial") if "trial" in header else None
    gcols = _columns(header, GOAL_COLUMNS, path) if any(c in header for c in GOAL_COLUMNS) else None
    out: dict[str, dict[str, np.ndarray]] = {}
    for line, cells in rows:
        name = cells[cols[0]] if cols[0] < len(cells) else ""
        if not name or len(name) > MAX_NAME_LENGTH:
            raise DataError(f"object name {name[:40]!r} is empty or longer than {MAX_NAME_LENGTH}",
                            file=str(path), line=line)
        trial = cells[tcol] if tcol is not None and tcol < len(cells) else ""
        p = np.array([_number(cells, c, path, line, a) for c, a in zip(cols[1:], "xyz")]) * scale
        if gcols is not None:
            given = [cells[c].strip() if c < len(cells) else "" for c in gcols]
            goal = (np.array([_number(cells, c, path, line, a) for c, a in zip(gcols, GOAL_COLUMNS)]) * scale
                    if any(given) else np.full(3, np.nan))
            p = np.vstack([p, goal])
        if np.any(np.abs(p) > MAX_COORD):
            raise DataError("object position further than a kilometre; check --units", file=str(path), line=line)
        group = out.setdefault(trial, {})
        if name in group:
            raise DataError(f"object {name!r} is listed twice" + (f" for trial {trial!r}" if trial else ""),
                            file=str(path), line=line)
        if len(group) >= MAX_OBJECTS:
            raise DataError(f"too many objects (> {MAX_OBJECTS})", file=str(path), line=line)
        group[name] = p
    if not out:
        raise DataError("no objects; expected rows name,x,y,z", file=str(path))
    return out


GOAL_COLUMNS = ("goal_x", "goal_y", "goal_z")  # optional: where the hand goes for the object


class _Samples:
    """A trial's samples as they are read: rows gathered a chunk at a time, converted and
    checked with numpy, kept in flat arrays (not a list per row).

    A chunk that fails a check is read again row by row to report the first fault exactly
    where and as a row-by-row reader would.
    """

    CHUNK = 1 << 15

    def __init__(self, path: Path, spec: ImportSpec, cols: tuple[int, int, int, int], max_samples: int):
        self.path, self.cols, self.max_samples = path, cols, max_samples
        self.tscale, self.pscale = TIME_UNITS[spec.time_units], UNITS[spec.units]
        self.t, self.x = array("d"), array("d")
        self.pending: list[tuple[int, list[str]]] = []

    def add(self, line: int, cells: list[str]) -> None:
        if len(self.t) + len(self.pending) >= self.max_samples:
            self.flush()
            raise DataError(f"with this row the trials hold more than {MAX_IMPORT_SAMPLES} samples, the most "
                            "one import holds; import the trials in parts", file=str(self.path), line=line)
        self.pending.append((line, cells))
        if len(self.pending) >= self.CHUNK:
            self.flush()

    def flush(self) -> None:
        rows, self.pending = self.pending, []
        if not rows:
            return
        ti, xi, yi, zi = self.cols
        try:
            block = np.array([(c[ti], c[xi], c[yi], c[zi]) for _, c in rows], dtype=float)
        except ValueError:
            block = None
        if block is not None:
            block[:, 0] *= self.tscale
            block[:, 1:] *= self.pscale
            times = block[:, 0]
            after = times[0] > self.t[-1] if self.t else True
            good = (after and bool(np.isfinite(block).all()) and bool((np.diff(times) > 0).all())
                    and bool((np.abs(block[:, 1:]) <= MAX_COORD).all()))
            if good:
                self.t.extend(times.tolist())
                self.x.extend(block[:, 1:].ravel().tolist())
                return
        for line, cells in rows:
            self._row(line, cells)

    def _row(self, line: int, cells: list[str]) -> None:
        path, (ti, xi, yi, zi), t = self.path, self.cols, self.t
        tv = _number(cells, ti, path, line, "time") * self.tscale
        if t and tv <= t[-1]:
            raise DataError(f"time {tv:g} s does not increase (previous row {t[-1]:g} s)",
                            file=str(path), line=line, col=ti + 1)
        p = [_number(cells, i, path, line, a) * self.pscale for i, a in zip((xi, yi, zi), "xyz")]
        if max(abs(c) for c in p) > MAX_COORD:
            raise DataError("position further than a kilometre; check --units", file=str(path), line=line)
        t.append(tv)
        self.x.extend(p)


def read_trial_csv(path: Path, spec: ImportSpec, objects: dict[str, np.ndarray],
                   max_samples: int = MAX_IMPORT_SAMPLES) -> tuple[Trial, int]:
    """One trial CSV as a Trial, and the number of rows skipped for a missing position.

    More than `max_samples` (what is left of the import's bound) is a DataError at the row
    past it.
    """
    header, rows = _csv_rows(path)
    ti, xi, yi, zi, gi = _columns(header, (spec.time, *spec.position, spec.target), path)
    samples = _Samples(path, spec, (ti, xi, yi, zi), max_samples)
    width = max(ti, xi, yi, zi, gi) + 1
    target: str | None = None
    skipped = 0
    for line, cells in rows:
        if len(cells) < width:
            cells = cells + [""] * (width - len(cells))
        g = cells[gi]
        if g and g != target:
            if target is not None:
                samples.flush()  # a fault in an earlier row is reported first
                raise DataError(f"a second target {g[:40]!r} (the trial's target is {target!r}); "
                                "one trial per file, one target per trial", file=str(path), line=line, col=gi + 1)
            target = g
        if cells[xi] == "" and cells[yi] == "" and cells[zi] == "":
            skipped += 1
            continue
        samples.add(line, cells)
    samples.flush()
    if target is None:
        raise DataError(f"the target column {spec.target!r} is empty in every row", file=str(path))
    if target not in objects:
        raise DataError(f"target {target[:40]!r} is not in the object table ({', '.join(sorted(objects)[:10])})",
                        file=str(path))
    if len(samples.t) < 2:
        raise DataError("a trial needs at least 2 samples with a position", file=str(path))
    names = tuple(objects)
    times = np.frombuffer(samples.t, dtype=float)
    placed = [np.asarray(objects[n], dtype=float).reshape(-1, 3) for n in names]  # position [, goal]
    origins = np.array([r[0] for r in placed])
    goals = np.array([r[1] if len(r) > 1 and np.isfinite(r[1]).all() else r[0] for r in placed])
    with_goals = any(len(r) > 1 and np.isfinite(r[1]).all() for r in placed)
    trial = Trial(target, names, goals, times - times[0],
                  np.frombuffer(samples.x, dtype=float).reshape(-1, 3).copy(), {"imported_from": path.name}, str(path),
                  origins=origins if with_goals else None)
    return trial, skipped


def import_trials(sources: list[Path], object_table: Path, spec: ImportSpec | None = None) -> ImportResult:
    """Every trial CSV of `sources` (files, or folders of *.csv) with the object table."""
    spec = spec or ImportSpec()
    obj_units = spec.object_units or spec.units
    if spec.units not in UNITS or obj_units not in UNITS or spec.time_units not in TIME_UNITS:
        raise DataError(f"units must be one of {', '.join(UNITS)} and time units one of {', '.join(TIME_UNITS)}")
    files: list[Path] = []
    for s in sources:
        if s.is_dir():
            files.extend(sorted(p for p in s.glob("*.csv") if p.resolve() != object_table.resolve()))
        elif s.exists() or s.is_symlink():  # a device or a pipe: refused, with why, when read
            files.append(s)
        else:
            raise DataError("no such file or folder", file=str(s))
    if not files:
        raise DataError("no trial files (*.csv)", file=str(sources[0]) if sources else None)
    if len(files) > MAX_TRIALS:
        raise DataError(f"too many trials ({len(files)} > {MAX_TRIALS})")
    table = read_object_table(object_table, UNITS[obj_units])
    shared = table.get("", {})
    unknown = sorted(set(table) - {""} - {f.stem for f in files})
    if unknown:
        raise DataError(f"the object table names trials that are not among the files: {', '.join(unknown[:5])}",
                        file=str(object_table))
    trials, skipped, samples = [], 0, 0
    for f in files:
        objs = {**shared, **table.get(f.stem, {})}
        if not objs:
            raise DataError(f"no objects for trial {f.stem!r} in the object table", file=str(object_table))
        tr, k = read_trial_csv(f, spec, objs, MAX_IMPORT_SAMPLES - samples)
        trials.append(tr)
        skipped += k
        samples += len(tr.t)
    return ImportResult(trials, skipped)
