"""Observed object states for a replay: a CSV `t,object,state`, one row per observation.

This stands in for the paper's object recognition ("able to recognise the particular state
in which an object can be"): from time t on, the object is seen in that state. Rows are
untrusted: bounded count, names checked against the scene by the supervisor, times in order.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

from afford.errors import DataError
from afford.untrusted.file_failure import cannot_read

COLUMNS = ("t", "object", "state")
MAX_ROWS = 100_000
MAX_FIELD = 64


def read_observed_states(path: str | Path) -> list[tuple[float, str, str]]:
    """(t [s], object, state) rows, in time order.

    Raises:
        DataError: a missing file or header, a malformed row (FILE:LINE: what is wrong).
    """
    name = str(path)
    try:
        f = open(path, newline="", encoding="utf-8")  # noqa: SIM115 (closed by the `with` below)
    except OSError as e:
        raise DataError(cannot_read(e, "the observed states"), file=name) from None
    out: list[tuple[float, str, str]] = []
    with f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header is None or tuple(h.strip() for h in header) != COLUMNS:
            raise DataError(f"the first line must be the header {','.join(COLUMNS)}", file=name, line=1)
        for row in reader:
            line = reader.line_num
            if not row or all(not c.strip() for c in row):
                continue
            if len(out) >= MAX_ROWS:
                raise DataError(f"more than {MAX_ROWS} observations; a replay takes at most {MAX_ROWS} (keep the changes of state only)", file=name, line=line)
            if len(row) != 3 or any(len(c) > MAX_FIELD for c in row):
                raise DataError("a row is t,object,state (3 short fields)", file=name, line=line)
            try:
                t = float(row[0])
            except ValueError:
                t = math.nan
            if not math.isfinite(t) or t < 0:
                raise DataError(f"t = {row[0].strip()!r} is not a time >= 0 [s]", file=name, line=line)
            if out and t < out[-1][0]:
                raise DataError(f"t = {t} is before the previous row's {out[-1][0]}; sort the rows by time", file=name, line=line)
            out.append((t, row[1].strip(), row[2].strip()))
    return out
