"""The measured object poses of a physics log (`simulate --physics`): obj.NAME.x .. .qw columns."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from afford.errors import DataError
from afford.physics.feedback import POSE_FIELDS
from afford.scene.model import quaternion_matrix


def read_logged_poses(path: str | Path) -> list[dict[str, np.ndarray]] | None:
    """Per row, {object: its measured 4x4 pose}; None for a log without pose columns.

    Called on a log read_log has already accepted (its size, rows and numbers bounded).
    Raises DataError on a pose that is not finite or whose quaternion is zero.
    """
    with Path(path).open(newline="", encoding="utf-8") as f:
        rows = csv.reader(f)
        header = [h.strip() for h in next(rows)]
        col = {name: i for i, name in enumerate(header)}
        names = [h[len("obj."):-len(".x")] for h in header if h.startswith("obj.") and h.endswith(".x")]
        if not names:
            return None
        missing = [f"obj.{n}.{f}" for n in names for f in POSE_FIELDS if f"obj.{n}.{f}" not in col]
        if missing:
            raise DataError(f"missing pose column(s) {', '.join(missing)}", file=str(path), line=1)
        out: list[dict[str, np.ndarray]] = []
        for line, row in enumerate(rows, start=2):
            if row:
                out.append({n: _pose([row[col[f"obj.{n}.{f}"]] for f in POSE_FIELDS], str(path), line)
                            for n in names})
        return out


def _pose(cells: list[str], src: str, line: int) -> np.ndarray:
    try:
        v = [float(c) for c in cells]
    except ValueError as e:
        raise DataError(f"a bad pose number ({e})", file=src, line=line) from None
    if not all(math.isfinite(x) for x in v) or not any(v[3:]):
        raise DataError("a pose that is not finite or has a zero quaternion", file=src, line=line)
    T = np.eye(4)
    T[:3, :3] = quaternion_matrix((v[3], v[4], v[5], v[6]))
    T[:3, 3] = v[:3]
    return T
