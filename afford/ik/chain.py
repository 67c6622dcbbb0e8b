"""The arm's kinematic chain as CasADi SX, from the pinocchio model's joint placements.

The PyPI pinocchio has no `pinocchio.casadi`, so the full solve builds FK and the Jacobian
symbolically from the same numbers (joint placements, the gripper frame's placement) and
can run several Gauss-Newton iterations inside one CasADi call. Tests compare it with
pinocchio.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

from afford.errors import IKError
from afford.ik.tolerances import LOG_SMALL_SIN, NORM_FLOOR

_AXES = {"JointModelRX": 0, "JointModelRY": 1, "JointModelRZ": 2}


def _rot(axis: int, q: ca.SX) -> ca.SX:
    c, s = ca.cos(q), ca.sin(q)
    if axis == 0:
        return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, c, -s), ca.horzcat(0, s, c))
    if axis == 1:
        return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def forward(model: Any, frame_id: int, q: ca.SX) -> tuple[ca.SX, ca.SX, ca.SX]:
    """Gripper position (3,), rotation (3, 3) and Jacobian (6, nq) in base axes, as SX.

    Raises:
        IKError: a joint that is not a revolute about x, y or z (Baxter has only those).
    """
    R, p = ca.SX.eye(3), ca.SX.zeros(3)
    origins, axes = [], []
    for i in range(1, model.njoints):
        kind = model.joints[i].shortname()
        if kind not in _AXES or model.parents[i] != i - 1:
            raise IKError(f"the SX chain handles serial revolute joints only, not {kind}")
        M = model.jointPlacements[i]
        p = p + R @ ca.DM(M.translation)
        R = R @ ca.DM(M.rotation)
        axis = _AXES[kind]
        origins.append(p)
        axes.append(R[:, axis])
        R = R @ _rot(axis, q[i - 1])
    F = model.frames[frame_id].placement
    p_ee = p + R @ ca.DM(F.translation)
    R_ee = R @ ca.DM(F.rotation)
    Jp = ca.horzcat(*[ca.cross(z, p_ee - o) for z, o in zip(axes, origins)])
    Jo = ca.horzcat(*axes)
    return p_ee, R_ee, ca.vertcat(Jp, Jo)


def rotation_log(R_e: ca.SX) -> tuple[ca.SX, ca.SX]:
    """log(R_e) as a rotation vector (3,) [rad] and its angle θ [rad], as pinocchio's log3.

    v = vee(R_e - R_eᵀ)/2 = sin θ · axis gives the axis except near θ = 0 (then log ≈ v) and
    θ = π, where v vanishes: there the axis is the largest column of (R_e + I)/2 = a aᵀ, signed
    to agree with v.
    """
    v = 0.5 * ca.vertcat(R_e[2, 1] - R_e[1, 2], R_e[0, 2] - R_e[2, 0], R_e[1, 0] - R_e[0, 1])
    s = ca.norm_2(v)
    c = ca.fmin(ca.fmax(0.5 * (R_e[0, 0] + R_e[1, 1] + R_e[2, 2] - 1.0), -1.0), 1.0)
    theta = ca.atan2(s, c)
    B = 0.5 * (R_e + ca.DM.eye(3))
    d0, d1, d2 = B[0, 0], B[1, 1], B[2, 2]
    col = ca.if_else(ca.logic_and(d0 >= d1, d0 >= d2), B[:, 0], ca.if_else(d1 >= d2, B[:, 1], B[:, 2]))
    a = col / ca.fmax(ca.norm_2(col), NORM_FLOOR)
    a = ca.if_else(ca.dot(a, v) < 0, -a, a)
    general = v * (theta / ca.fmax(s, NORM_FLOOR))
    return ca.if_else(s > LOG_SMALL_SIN, general, ca.if_else(c < 0, theta * a, v)), theta


def as_numpy_check(model: Any, frame_id: int, q: np.ndarray) -> tuple[np.ndarray, ...]:
    """Evaluate `forward` numerically (for tests): (p, R, J) as numpy arrays."""
    qs = ca.SX.sym("q", model.nq)
    f = ca.Function("fk", [qs], list(forward(model, frame_id, qs)))
    return tuple(np.array(x.full()).squeeze() if x.shape[1] == 1 else np.array(x.full()) for x in f(q))
