"""What one control tick accepts from outside: time, hand, gripper, object poses, q0.

Everything a caller hands to `Supervisor.step` is untrusted (a tracker, a network message, a
recording). A sample this module cannot turn into finite numbers in their range (a hand in
the workspace, a gripper in [0, 1]) is a bad sample: the supervisor holds its last command and
nothing else changes, so one wild value (t = inf, a hand at 1e200 m) cannot poison the
velocity filters for the rest of the run. The recording readers skip such rows with the same
test and the same words (`checked_sample`). Object poses are different: the caller states
them, so a bad one is an InputError and nothing of it is applied (`checked_poses` checks all
of them before any is used).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from typing import Any

import numpy as np

from afford.constraints.constraint_protocol import mat3
from afford.errors import InputError
from afford.untrusted.describe import describe

MAX_TIME = 1e12  # [s] 31 700 years: time.time() (1.7e9) fits, inf and 1e300 do not
# A box around the reach of every known robot (afford/robots/*.yaml: 1.88 m the longest), base
# frame [m]: a hand mapped outside it is a tracking or mapping fault (a wrong offset, a lost
# skeleton), never a place the operator means.
WORKSPACE = ((-2.0, 2.0), (-2.0, 2.0), (-1.0, 2.0))
BAD_SAMPLE = "bad sample"  # the reason of a sample that is not numbers at all
GAP = np.full(3, math.nan)  # the hand of a tick without a sample: the supervisor holds (a tracking gap)
GAP.setflags(write=False)
MAX_POSITION = 1e3  # [m] per axis: an object further than a kilometre is not in the scene

# whatever converting a caller's value raises (TypeError, ValueError, OverflowError, or the
# value's own __float__ failing): the sample is not understood, so it is a bad one
_NUMBER_ERRORS = (Exception,)


def checked_time(t: Any) -> float | None:
    """t as a float, or None when it is not a finite real number within ±MAX_TIME."""
    if isinstance(t, (str, bytes)):
        return None
    try:
        v = float(t)
    except _NUMBER_ERRORS:
        return None
    return v if -MAX_TIME <= v <= MAX_TIME else None  # NaN fails both comparisons


def _hand(hand: Any) -> np.ndarray | None:
    """The hand as a float (3,) array [m] of its own, or None.

    Accepted: a numeric array of shape (3,), or a list or tuple of 3 real numbers; text that
    looks like numbers is not a hand.
    """
    if isinstance(hand, np.ndarray):
        if hand.dtype.kind not in "biuf":  # text, objects, complex: not understood
            return None
    elif not (isinstance(hand, (list, tuple)) and len(hand) == 3
              and all(isinstance(v, numbers.Real) for v in hand)):
        return None
    try:
        x = np.array(hand, dtype=float)  # a copy: the caller may reuse its buffer next tick
    except _NUMBER_ERRORS:
        return None
    return x if x.shape == (3,) else None


def _gripper(g: Any) -> float | None:
    """The gripper command as a float, or None when it is not a number."""
    if g is None or isinstance(g, (str, bytes)):
        return None
    try:
        return float(g)
    except _NUMBER_ERRORS:
        return None


def _gripper_problem(g: float) -> str | None:
    if not 0.0 <= g <= 1.0:  # NaN fails
        return f"gripper = {g} is outside [0, 1]"
    return None


(_X0, _X1), (_Y0, _Y1), (_Z0, _Z1) = WORKSPACE


def _hand_problem(v: list[float]) -> str | None:
    if _X0 <= v[0] <= _X1 and _Y0 <= v[1] <= _Y1 and _Z0 <= v[2] <= _Z1:
        return None
    for value, (lo, hi), axis in zip(v, WORKSPACE, "xyz"):
        if not lo <= value <= hi:
            return (f"hand {axis} = {value:g} m is outside the workspace "
                    f"({', '.join(f'{a} {lo:g}..{hi:g}' for a, (lo, hi) in zip('xyz', WORKSPACE))} m)")
    return None


def checked_sample(hand: Any, gripper: Any) -> tuple[np.ndarray, float] | str:
    """The hand (3,) [m, base] and the gripper (0 open .. 1 closed) as floats, or what is wrong.

    The hand is an array of its own, read-only. What is wrong is said in words for numbers
    out of range (a gripper of 2.0, a hand outside WORKSPACE), else BAD_SAMPLE (text, a
    wrong shape, a non-finite hand: a tracking gap).
    """
    x = _hand(hand)
    if x is None:
        return BAD_SAMPLE
    v = x.tolist()
    if not (math.isfinite(v[0]) and math.isfinite(v[1]) and math.isfinite(v[2])):
        return BAD_SAMPLE
    g = _gripper(gripper)
    problem = (_gripper_problem(g) if g is not None else None) or _hand_problem(v)
    if problem is not None:
        return problem
    if g is None:
        return BAD_SAMPLE
    x.setflags(write=False)
    return x, g


def checked_intent(intent: Any) -> bool:
    """Whether an intent override is usable: None or a string."""
    return intent is None or isinstance(intent, str)


def checked_pose(node: str, pose: Any, current: np.ndarray) -> np.ndarray:
    """One observed pose as a 4x4 (base <- object): a position (3,) keeps the current rotation.

    Raises:
        InputError: not 3 or 4x4 numbers, non-finite, beyond ±MAX_POSITION, a rotation part
            that is not a rotation, or a last row other than [0, 0, 0, 1].
    """
    if isinstance(pose, (str, bytes)):
        raise InputError(f"pose of {node!r} is text; expected [x, y, z] or a 4x4 matrix")
    try:
        a = np.array(pose, dtype=float)
    except _NUMBER_ERRORS:
        raise InputError(f"pose of {node!r} is not numbers; expected [x, y, z] or a 4x4 matrix") from None
    if a.shape == (3,):
        p = current.copy()
        p[:3, 3] = a
        a = p
    if a.shape != (4, 4):
        raise InputError(f"pose of {node!r} has shape {a.shape}; expected (3,) or (4, 4)")
    if not np.all(np.isfinite(a)):
        raise InputError(f"pose of {node!r} is not finite; give finite numbers [m]")
    if np.any(np.abs(a[:3, 3]) > MAX_POSITION):
        raise InputError(f"pose of {node!r} is further than {MAX_POSITION:g} m from the base; give it in metres "
                         "in the robot's base frame")
    if not np.array_equal(a[3], [0.0, 0.0, 0.0, 1.0]):
        raise InputError(f"pose of {node!r}: the last row must be [0, 0, 0, 1]")
    try:
        mat3(a[:3, :3], f"the rotation of {node!r}'s pose")
    except ValueError as e:
        raise InputError(f"pose of {node!r}: {e}") from None
    return a


def checked_poses(poses: Any, known: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Every observed pose checked (node -> 4x4) before any is used; InputError on the first bad one."""
    if not isinstance(poses, Mapping):
        raise InputError(f"poses must be a mapping node -> pose, not {type(poses).__name__}; "
                         "pass e.g. {'pot': [0.8, 0.25, -0.05]}")
    out: dict[str, np.ndarray] = {}
    for node, pose in poses.items():
        if not isinstance(node, str) or node not in known:
            raise InputError(f"unknown object node {describe(node)} in the observed poses; the scene's nodes are "
                             f"{', '.join(sorted(known)[:20])}")
        out[node] = checked_pose(node, pose, known[node])
    return out


def checked_q0(q0: Any, n: int) -> np.ndarray:
    """Initial joint positions: n finite numbers (they may lie beyond the limits; see _safe)."""
    try:
        q = np.array(q0, dtype=float)
    except _NUMBER_ERRORS:
        raise InputError(f"q0 must be joint positions [rad]; give {n} numbers") from None
    if q.shape != (n,) or not np.all(np.isfinite(q)):
        raise InputError(f"q0 must be {n} finite joint positions [rad]; got shape {q.shape}")
    if np.any(np.abs(q) > 10 * math.pi):
        raise InputError("q0 has a joint beyond ±10π rad; give joint positions in radians")
    return q


def checked_period(dt: Any) -> float:
    """The control period [s]: a real number from 1e-5 to 1 s, or InputError."""
    v = None if isinstance(dt, (str, bytes, bool)) else checked_time(dt)
    if v is None or not 1e-5 <= v <= 1.0:
        raise InputError(f"dt must be a control period from 1e-5 to 1 s, not {describe(dt)}")
    return v
