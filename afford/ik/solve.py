"""Full inverse kinematics: the tick's QP iterated to convergence, with random restarts.

Used by the benchmark (random reachable targets, beside TRAC-IK's published figures) and to
find start postures. Each iteration is one QP of afford/ik/qp.py with no centring (k = 0),
a Levenberg-Marquardt damping w_c = λ that shrinks with the error (Gauss-Newton near the
solution, so the last iterations converge quadratically), joint limits as hard bounds and a
trust region |dq_i| <= vmax_i · TRUST [rad]. An attempt that stalls restarts from a random
posture inside the limits.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from afford.ik.inputs import nearest_rotation
from afford.ik.kinematics import rotation_error

TRUST = 0.4  # [s] "dt" of an iteration: the trust region is vmax · TRUST (0.6 rad shoulder, 1.6 wrist)
ROT_WEIGHT = 0.3  # [m²/rad²] relative weight of the rotation error in a pose solve
DAMPING = 1e-3  # λ = DAMPING · min(1, |e|²) + 1e-9  [1/rad²]


@dataclass(frozen=True)
class IKResult:
    """The outcome of `solve_ik`.

    Attributes:
        q: the best joints found [rad] (7,), inside the limits.
        success: whether the error fell below the tolerances.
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


def solve_ik(ik, p_target, R_target=None, q0=None, max_iters: int = 60, tol: float = 1e-5,
             rot_tol: float = 1e-5, max_restarts: int = 20, timeout: float = 0.005,
             rng: np.random.Generator | None = None) -> IKResult:
    """Solve fk(q) = (p_target, R_target) (position only if R_target is None).

    Args:
        ik: an ArmIK (its model and its QP without rows are used).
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
    qp = ik._qp(0)
    qp.p_target[:] = p_t
    qp.dt[0] = TRUST
    qp.axis[:] = 0.0
    qp.e_o[:] = 0.0
    w = qp.w
    w[:] = (1.0, ROT_WEIGHT if pose else 0.0, 0.0, DAMPING, 0.0)
    start = time.perf_counter()
    iters, best = 0, (math.inf, math.inf, q.copy())
    for attempt in range(max_restarts + 1):
        prev = math.inf
        for _ in range(max_iters):
            p, R, J = ik.kin.fk_jacobian(q)
            ex, ey, ez = (p_t - p).tolist()
            e2 = ex * ex + ey * ey + ez * ez
            r2 = 0.0
            if pose:
                e_o = rotation_error(R_t, R)
                r2 = float(e_o @ e_o)
                qp.e_o[:] = e_o
            if e2 + r2 < best[0] ** 2 + best[1] ** 2:
                best = (math.sqrt(e2), math.sqrt(r2), q.copy())
            if e2 <= tol * tol and r2 <= rot_tol * rot_tol:
                return IKResult(q.copy(), True, iters, math.sqrt(e2), math.sqrt(r2), attempt)
            total = e2 + ROT_WEIGHT * r2
            if total > 0.999 * prev and iters and total > 1e-8:  # stalled (local minimum, limits)
                break
            prev = total
            qp.q[:] = q
            qp.J[:] = J
            qp.p[:] = p
            w[3] = DAMPING * min(1.0, total) + 1e-9
            qp()
            viol, s, kkt = qp.check.tolist()
            iters += 1
            if not (viol <= 1e-9 and math.isfinite(s)):
                break
            q = qp.q_next.copy()
        if time.perf_counter() - start > timeout:
            break
        q = rng.uniform(ik.lower, ik.upper)
    e, r, q = best
    return IKResult(q, False, iters, e, r, attempt)
