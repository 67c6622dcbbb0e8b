"""The success rule: the gripper within the tolerances of the grasp point, held, then closed.

"Within": its distance from the grasp axis is at most `lateral_tol` and its distance from the
grasp point along the axis at most `height_tol`. The operator closes the gripper at the first
instant the gripper has stayed within for `dwell` seconds without a break; the trial then
succeeds, with that instant as its task time. Not done by `time_limit`: a failure.
`first_success` applies the rule to a whole trajectory; `DwellMonitor` applies it tick by
tick (the closed loop uses it); both give the same instant.
"""

from __future__ import annotations

import numpy as np

from afford.sim.experiment.params import TaskParams


def errors(ee, point, axis) -> tuple[np.ndarray, np.ndarray]:
    """Lateral distance from the grasp axis and signed height above the point [m].

    Args:
        ee: gripper positions, shape (3,) or (n, 3) [m].
        point: the grasp point (3,) [m]; axis: the approach axis (3,), any length.
    """
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    d = np.atleast_2d(np.asarray(ee, float)) - np.asarray(point, float)
    h = d @ a
    lat = np.linalg.norm(d - np.outer(h, a), axis=1)
    return lat, h


def within(ee, point, axis, task: TaskParams) -> np.ndarray:
    lat, h = errors(ee, point, axis)
    return (lat <= task.lateral_tol) & (np.abs(h) <= task.height_tol)


def first_success(t, ee, point, axis, task: TaskParams = TaskParams()) -> float | None:
    """The close instant [s] of a trajectory (t (n,) [s], ee (n, 3) [m]), or None (failure).

    The streak starts at the first sample within; it must last `dwell` (t_k − t_start ≥ dwell
    up to a nanosecond) with every sample within, before `time_limit`.
    """
    t = np.asarray(t, float)
    ok = within(ee, point, axis, task)
    start = None
    for k in range(len(t)):
        if t[k] > task.time_limit + 1e-9:
            break
        if not ok[k]:
            start = None
            continue
        if start is None:
            start = t[k]
        if t[k] - start >= task.dwell - 1e-9:
            return float(t[k])
    return None


class DwellMonitor:
    """The same rule, one sample at a time: `update(t, ee)` is True at the close instant."""

    def __init__(self, point, axis, task: TaskParams = TaskParams()):
        a = np.asarray(axis, float)
        self.axis = a / np.linalg.norm(a)
        self.point = np.asarray(point, float)
        self.task = task
        self.start: float | None = None
        self.done_at: float | None = None

    def update(self, t: float, ee) -> bool:
        if self.done_at is not None:
            return False
        # the offline rule's own test (`within`): the same rounding, so the same instant at the edge
        if not within(ee, self.point, self.axis, self.task)[0] or t > self.task.time_limit + 1e-9:
            self.start = None
            return False
        if self.start is None:
            self.start = t
        if t - self.start >= self.task.dwell - 1e-9:
            self.done_at = t
            return True
        return False
