"""Full inverse kinematics: damped Gauss-Newton QPs to convergence, with random restarts.

Used by the benchmark (random reachable targets, beside TRAC-IK's published figures) and to
find start postures. Each iteration is one small QP (afford/ik/qp.py `build_newton`): the
pose error's Gauss-Newton model, Levenberg-Marquardt damping λ (shrunk after a step that
lowers the error, raised and the step undone after one that does not, so the last
iterations are plain Gauss-Newton and converge quadratically), joint limits as hard bounds
and a trust region |dq_i| <= vmax_i · TRUST. An attempt that stalls restarts from a random
posture inside the limits.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from afford.ik.inputs import nearest_rotation
from afford.ik.kinematics import rotation_error
from afford.ik.qp import BufferedFunction, build_newton

TRUST = 0.4  # [s] the trust region is vmax · TRUST: 0.6 rad at the shoulder, 1.6 at the wrist
ROT_WEIGHT = 0.3  # [m²/rad²] weight of the rotation error against the position's in a pose solve
LAMBDA0, LAMBDA_MIN, LAMBDA_MAX = 1e-3, 1e-9, 1.0  # [1/rad²] LM damping: start, floor, give up


@dataclass(frozen=True)
class IKResult:
    """The outcome of `solve_ik`.

    Attributes:
        q: the best joints found [rad] (7,), inside the limits.
        success: whether the errors fell below the tolerances.
        iterations: QP iterations over all attempts.
        error: the final position error [m].
        rotation_error: the final rotation error [rad] (0 in a position-only solve).
        restarts: attempts after the first.
    """

    q: np.ndarray
    success: bool
    iterations: int
    error: float
    rotation_error: float = 0.0
    restarts: int = 0


def _newton(ik) -> BufferedFunction:
    f = getattr(ik, "_newton", None)
    if f is None:
        f = ik._newton = BufferedFunction(build_newton(ik.solver, ik.lower, ik.upper, ik.vmax * TRUST))
    return f


def solve_ik(ik, p_target, R_target=None, q0=None, max_iters: int = 40, tol: float = 1e-5,
             rot_tol: float = 1e-5, max_restarts: int = 50, timeout: float = 0.005,
             rng: np.random.Generator | None = None) -> IKResult:
    """Solve fk(q) = (p_target, R_target) (position only if R_target is None).

    Args:
        ik: an ArmIK (its kinematics, limits and solver plugin are used).
        p_target: position [m] (3,), base frame.
        R_target: rotation (3, 3), or None for a position-only solve.
        q0: start [rad] (7,); default ik.q_neutral. Clipped into the limits.
        max_iters: iterations per attempt.
        tol: position tolerance [m]; rot_tol: rotation tolerance [rad].
        max_restarts: random restarts after the first attempt.
        timeout: wall-clock limit over all attempts [s] (TRAC-IK's default is 5 ms).
        rng: the restarts' random source (default: seeded, so results repeat).
    """
    p_t = np.asarray(p_target, dtype=float)
    pose = R_target is not None
    R_t = nearest_rotation(np.asarray(R_target, dtype=float)) if pose else None
    rng = rng or np.random.default_rng(0)
    q = np.clip(ik.q_neutral if q0 is None else np.asarray(q0, dtype=float), ik.lower, ik.upper)
    f = _newton(ik)
    fq, fJ, fe, fw = f.ins
    Jv = fJ.reshape(7, 6).T
    q_next, check = f.outs
    fw[0] = ROT_WEIGHT if pose else 0.0
    wr = ROT_WEIGHT if pose else 0.0
    kin, tol2, rtol2 = ik.kin, tol * tol, rot_tol * rot_tol
    start = time.perf_counter()
    iters, best = 0, (math.inf, 0.0, 0.0, q.copy())
    for attempt in range(max_restarts + 1):
        lam, prev, q_prev = LAMBDA0, math.inf, q
        for _ in range(max_iters):
            p, R, J = kin.fk_jacobian(q)
            e = p_t - p
            e2 = float(e @ e)
            if pose:
                e_o = rotation_error(R_t, R)
                r2 = float(e_o @ e_o)
            else:
                r2 = 0.0
            total = e2 + wr * r2
            if total >= prev:  # the step did not help: undo it, damp harder
                lam *= 10.0
                if lam > LAMBDA_MAX:
                    break
                q = q_prev
                p, R, J = kin.fk_jacobian(q)
                e = p_t - p
                if pose:
                    e_o = rotation_error(R_t, R)
            else:
                if total < best[0]:
                    best = (total, e2, r2, q)
                if e2 <= tol2 and r2 <= rtol2:
                    return IKResult(q.copy(), True, iters, math.sqrt(e2), math.sqrt(r2), attempt)
                lam = max(lam * 0.1, LAMBDA_MIN)
                prev, q_prev = total, q
            fq[:] = q
            Jv[:] = J
            fe[:3] = e
            if pose:
                fe[3:] = e_o
            fw[1] = lam
            f()
            iters += 1
            viol, s = check.tolist()
            if not (viol <= 1e-9 and math.isfinite(s)):
                break
            q = q_next.copy()
        if time.perf_counter() - start > timeout:
            break
        q = rng.uniform(ik.lower, ik.upper)
    _, e2, r2, q = best
    return IKResult(q.copy(), False, iters, math.sqrt(e2), math.sqrt(r2), attempt)
