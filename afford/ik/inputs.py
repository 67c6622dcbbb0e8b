"""Checking what a tick is given: constraint rows and target rotations from other modules."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from afford.ik.tolerances import NORM_FLOOR, ORTHONORMAL_TOL, ROW_NORM2_FLOOR

NO_ROWS = (np.zeros((0, 3)), np.zeros(0))
_I3 = np.eye(3)


def clean_rows(rows: Any) -> tuple[tuple[np.ndarray, np.ndarray], bool]:
    """The usable rows of (A (m, 3), b (m,)) and whether any were dropped.

    A row with a non-finite number or a zero normal says nothing usable and is dropped; a
    wrongly shaped argument gives no rows. Rows are normalised later, inside the QP.
    """
    if rows is None:
        return NO_ROWS, False
    try:
        A = np.atleast_2d(np.asarray(rows[0], dtype=float))
        b = np.atleast_1d(np.asarray(rows[1], dtype=float))
    except (TypeError, ValueError, IndexError):
        return NO_ROWS, True
    if A.size == 0 and b.size == 0:
        return NO_ROWS, False
    if A.ndim != 2 or A.shape[1] != 3 or b.shape != (A.shape[0],):
        return NO_ROWS, True
    # Fast path for the usual case (all finite, no zero normal); a sum that overflows goes slow.
    if math.isfinite(float(A.sum() + b.sum())) and float((A * A).sum(axis=1).min()) > ROW_NORM2_FLOOR:
        return (A, b), False
    keep = np.isfinite(A).all(axis=1) & np.isfinite(b) & (np.abs(A).sum(axis=1) > NORM_FLOOR)
    if keep.all():
        return (A, b), False
    return (A[keep], b[keep]), True


def nearest_rotation(R: np.ndarray) -> np.ndarray:
    """The rotation nearest to R (a caller's matrix may have drifted from orthonormal)."""
    a, b, c, d, e, f, g, h, i = R.ravel().tolist()
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)  # np.linalg.det is slow for a 3x3 in a tick
    if det > 0 and np.abs(R.T @ R - _I3).max() < ORTHONORMAL_TOL:
        return R
    U, _, Vt = np.linalg.svd(R)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt)) or 1.0])
    nearest: np.ndarray = U @ D @ Vt
    return nearest


def unit_axis(axis: ArrayLike) -> np.ndarray | None:
    """axis / |axis|, or None when it is not 3 finite numbers of non-zero length."""
    a = np.asarray(axis, dtype=float)
    if a.shape != (3,) or not np.isfinite(a).all():
        return None
    n = float(np.sqrt(a @ a))
    return a / n if n > NORM_FLOOR else None
