"""A serial arm's kinematic chain as CasADi SX, from the pinocchio model's joint placements.

The PyPI pinocchio has no `pinocchio.casadi`, so the full solve builds FK and the Jacobian
symbolically from the same numbers (joint placements and axes, the tool frame's placement) and
can run several Gauss-Newton iterations inside one CasADi call. Tests compare it with
pinocchio.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import casadi as ca
import numpy as np

from afford.errors import IKError
from afford.ik.tolerances import LOG_SMALL_SIN, NORM_FLOOR

_UNIT = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}
ONE_AXIS_TOL = 1e-12  # a motion subspace with both a linear and an angular part beyond this is refused


class JointMotion(NamedTuple):
    """How one joint moves its child: about (revolute) or along (prismatic) a unit axis."""

    prismatic: bool
    unbounded: bool  # a continuous joint: an angle without limits (pinocchio stores cos, sin)
    axis: tuple[float, float, float]  # in the joint's frame


def joint_motions(model: Any) -> list[JointMotion]:
    """Each joint's motion on a serial chain (joint i's parent is joint i - 1), from its motion subspace.

    A joint with one velocity is revolute (a continuous one has two configuration values, cos
    and sin) or prismatic along its subspace's axis, whatever pinocchio's class for it (RX, RZ,
    RevoluteUnaligned, RUBZ, PY, PrismaticUnaligned, ...).

    Raises:
        IKError: a branching model, or a joint that is not one rotation or one translation.
    """
    import pinocchio as pin

    q0, out = pin.neutral(model), []
    for i in range(1, model.njoints):
        if model.parents[i] != i - 1:
            raise IKError(f"the chain must be serial: joint {model.names[i]} does not follow {model.names[i - 1]}")
        joint = model.joints[i]
        kind = joint.shortname()
        if joint.nv != 1 or joint.nq not in (1, 2):
            raise IKError(f"joint {model.names[i]}: the chain handles revolute, continuous and prismatic joints, not {kind}")
        data = joint.createData()
        joint.calc(data, q0)
        S = np.asarray(data.S, dtype=float).ravel()
        lin, ang = S[:3], S[3:]
        if min(np.linalg.norm(lin), np.linalg.norm(ang)) > ONE_AXIS_TOL:
            raise IKError(f"joint {model.names[i]}: the chain handles a rotation or a translation, not both ({kind})")
        prismatic = bool(np.linalg.norm(ang) <= ONE_AXIS_TOL)
        v = lin if prismatic else ang
        x, y, z = (float(a) for a in v / np.linalg.norm(v))
        out.append(JointMotion(prismatic, joint.nq == 2, (x, y, z)))
    return out


def _rot(axis: tuple[float, float, float], q: ca.SX) -> ca.SX:
    c, s = ca.cos(q), ca.sin(q)
    if axis == _UNIT["X"]:
        return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, c, -s), ca.horzcat(0, s, c))
    if axis == _UNIT["Y"]:
        return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))
    if axis == _UNIT["Z"]:
        return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))
    # Rodrigues: R = I + sin q K + (1 - cos q) K², K the axis' cross-product matrix
    x, y, z = axis
    K = ca.DM([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return ca.DM.eye(3) + s * K + (1 - c) * (K @ K)


def forward(model: Any, frame_id: int, q: ca.SX) -> tuple[ca.SX, ca.SX, ca.SX]:
    """Tool position (3,), rotation (3, 3) and Jacobian (6, n) in base axes, as SX.

    q holds one value per joint: an angle [rad] (a continuous joint's too) or a length [m].

    Raises:
        IKError: a joint that `joint_motions` does not handle.
    """
    R, p = ca.SX.eye(3), ca.SX.zeros(3)
    origins, axes, prismatic = [], [], []
    for i, motion in enumerate(joint_motions(model), start=1):
        M = model.jointPlacements[i]
        p = p + R @ ca.DM(M.translation)
        R = R @ ca.DM(M.rotation)
        axis = R @ ca.DM(motion.axis)
        origins.append(p)
        axes.append(axis)
        prismatic.append(motion.prismatic)
        if motion.prismatic:
            p = p + axis * q[i - 1]
        else:
            R = R @ _rot(motion.axis, q[i - 1])
    F = model.frames[frame_id].placement
    p_ee = p + R @ ca.DM(F.translation)
    R_ee = R @ ca.DM(F.rotation)
    zero = ca.SX.zeros(3)
    Jp = ca.horzcat(*[z if pr else ca.cross(z, p_ee - o) for z, o, pr in zip(axes, origins, prismatic)])
    Jo = ca.horzcat(*[zero if pr else z for z, pr in zip(axes, prismatic)])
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
    """Evaluate `forward` numerically (for tests): (p, R, J) as numpy arrays; q one value per joint."""
    qs = ca.SX.sym("q", model.nv)
    f = ca.Function("fk", [qs], list(forward(model, frame_id, qs)))
    return tuple(np.array(x.full()).squeeze() if x.shape[1] == 1 else np.array(x.full()) for x in f(q))
