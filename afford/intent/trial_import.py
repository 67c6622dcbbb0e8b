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
from afford.untrusted.file_failure import cannot_read

UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}
TIME_UNITS = {"s": 1.0, "ms": 0.001}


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


def _read_csv(path: Path) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """Header and (line number, cells) rows of a bounded CSV file."""
    try:
        size = path.stat().st_size
        if size > MAX_TRIAL_BYTES:
            raise DataError(f"file too large ({size} bytes > {MAX_TRIAL_BYTES})", file=str(path))
        text = path.read_text(encoding="utf-8-sig")
    except OSError as e:
        raise DataError(cannot_read(e), file=str(path)) from None
    except UnicodeDecodeError as e:
        raise DataError(f"cannot read: {e}; save it as UTF-8", file=str(path)) from None
    reader = csv.reader(io.StringIO(text))
    try:
        header = [h.strip() for h in next(reader)]
    except StopIteration:
        raise DataError("empty file; expected a header line", file=str(path), line=1) from None
    except csv.Error as e:
        raise DataError(f"not CSV: {e}", file=str(path), line=1) from None
    rows: list[tuple[int, list[str]]] = []
    try:
        for cells in reader:
            if len(rows) >= MAX_SAMPLES:
                raise DataError(f"too many rows (> {MAX_SAMPLES})", file=str(path), line=reader.line_num)
            if any(c.strip() for c in cells):
                rows.append((reader.line_num, [c.strip() for c in cells]))
    except csv.Error as e:
        raise DataError(f"not CSV: {e}", file=str(path), line=reader.line_num) from None
    return header, rows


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
    """{trial stem or "": {name: position [m]}} from the object table."""
    header, rows = _read_csv(path)
    cols = _columns(header, ("name", "x", "y", "z"), path)
    tcol = header.index("trial") if "trial" in header else None
    out: dict[str, dict[str, np.ndarray]] = {}
    for line, cells in rows:
        name = cells[cols[0]] if cols[0] < len(cells) else ""
        if not name or len(name) > MAX_NAME_LENGTH:
            raise DataError(f"object name {name[:40]!r} is empty or longer than {MAX_NAME_LENGTH}",
                            file=str(path), line=line)
        trial = cells[tcol] if tcol is not None and tcol < len(cells) else ""
        p = np.array([_number(cells, c, path, line, a) for c, a in zip(cols[1:], "xyz")]) * scale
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


def read_trial_csv(path: Path, spec: ImportSpec, objects: dict[str, np.ndarray]) -> tuple[Trial, int]:
    """One trial CSV as a Trial, and the number of rows skipped for a missing position."""
    header, rows = _read_csv(path)
    ti, xi, yi, zi, gi = _columns(header, (spec.time, *spec.position, spec.target), path)
    tscale, pscale = TIME_UNITS[spec.time_units], UNITS[spec.units]
    t: list[float] = []
    x: list[list[float]] = []
    target: str | None = None
    skipped = 0
    for line, cells in rows:
        g = cells[gi] if gi < len(cells) else ""
        if g:
            if target is not None and g != target:
                raise DataError(f"a second target {g[:40]!r} (the trial's target is {target!r}); "
                                "one trial per file, one target per trial", file=str(path), line=line, col=gi + 1)
            target = g
        if all((cells[i] if i < len(cells) else "") == "" for i in (xi, yi, zi)):
            skipped += 1
            continue
        tv = _number(cells, ti, path, line, "time") * tscale
        if t and tv <= t[-1]:
            raise DataError(f"time {tv:g} s does not increase (previous row {t[-1]:g} s)",
                            file=str(path), line=line, col=ti + 1)
        p = [_number(cells, i, path, line, a) * pscale for i, a in zip((xi, yi, zi), "xyz")]
        if max(abs(c) for c in p) > MAX_COORD:
            raise DataError("position further than a kilometre; check --units", file=str(path), line=line)
        t.append(tv)
        x.append(p)
    if target is None:
        raise DataError(f"the target column {spec.target!r} is empty in every row", file=str(path))
    if target not in objects:
        raise DataError(f"target {target[:40]!r} is not in the object table ({', '.join(sorted(objects)[:10])})",
                        file=str(path))
    if len(t) < 2:
        raise DataError("a trial needs at least 2 samples with a position", file=str(path))
    names = tuple(objects)
    trial = Trial(target, names, np.array([objects[n] for n in names]), np.array(t) - t[0],
                  np.array(x), {"imported_from": path.name}, str(path))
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
        elif s.is_file():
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
    trials, skipped = [], 0
    for f in files:
        objs = {**shared, **table.get(f.stem, {})}
        if not objs:
            raise DataError(f"no objects for trial {f.stem!r} in the object table", file=str(object_table))
        tr, k = read_trial_csv(f, spec, objs)
        trials.append(tr)
        skipped += k
    return ImportResult(trials, skipped)
