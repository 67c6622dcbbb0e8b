"""Full inverse kinematics: damped Gauss-Newton QPs to convergence, with restarts.

Used by the benchmark (random reachable targets, beside TRAC-IK's published figures) and to
find start postures. One iteration is one CasADi call (`build_newton`): FK and Jacobian from
the SX chain (afford/ik/chain.py, the pinocchio model's numbers), the pose error, and a QP
with the Gauss-Newton model, Levenberg-Marquardt damping λ = λ0 min(1, |e|²) (plain
Gauss-Newton near the solution, so the last iterations converge quadratically), the joint
limits as hard bounds and a trust region |dq_i| <= vmax_i · TRUST. An attempt that stalls
restarts: first from the stored random postures whose poses lie nearest the target, then
from fresh random postures.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from afford.ik.chain import forward, rotation_log
from afford.ik.inputs import nearest_rotation
from afford.ik.qp import SOLVER_OPTIONS, BufferedFunction, gram
from afford.ik.tolerances import LM_DAMPING_FLOOR

if TYPE_CHECKING:
    from afford.ik.arm import ArmIK

TRUST = 0.4  # [s] the trust region is vmax · TRUST: 0.6 rad at the shoulder, 1.6 at the wrist
ROT_WEIGHT = 0.3  # [m²/rad²] weight of the rotation error against the position's in a pose solve
LAMBDA0 = 1e-3  # [1/rad²] LM damping scale
STALL = 3  # iterations without a 1 % improvement that end an attempt
SEEDS = 256  # random postures stored for restarts
NEAREST_SEEDS = 3  # restarts taken from the stored postures nearest the target


@dataclass(frozen=True)
class IKResult:
    """The outcome of `solve_ik`.

    Attributes:
        q: the best joints found [rad] (n,), inside the limits.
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


def build_newton(ik: ArmIK, solver: str) -> ca.Function:
    """(q, p_t, R_t, w) -> (q_next, err): one damped Gauss-Newton QP step; err = (|e_p|², θ²) at q.

    w = (w_rot, λ0): w_rot = 0 solves for the position only.
    """
    n = ik.n
    q, pt, Rt, w = ca.SX.sym("q", n), ca.SX.sym("p_t", 3), ca.SX.sym("R_t", 3, 3), ca.SX.sym("w", 2)
    p, R, J = forward(ik.model.model, ik.model.frame_id, q)
    e, (e_o, theta) = pt - p, rotation_log(Rt @ R.T)
    e2, r2 = ca.dot(e, e), theta * theta
    lam = w[1] * ca.fmin(1.0, e2 + w[0] * r2) + LM_DAMPING_FLOOR
    Jp, Jo = J[:3, :], J[3:, :]
    H = gram(ca.vertcat(Jp, ca.sqrt(w[0]) * Jo)) + lam * ca.DM.eye(n)
    g = -(Jp.T @ e + w[0] * (Jo.T @ e_o))
    cap = ca.DM(ik.vmax * TRUST)
    lo = ca.fmin(ca.fmax(ca.DM(ik.lower) - q, -cap), cap)
    hi = ca.fmin(ca.fmax(ca.DM(ik.upper) - q, -cap), cap)
    prep = ca.Function("newton_prep", [q, pt, Rt, w], [ca.densify(H), g, lo, hi, ca.vertcat(e2, r2)])
    conic = ca.conic("newton_qp", solver, {"h": ca.Sparsity.dense(n, n), "a": ca.Sparsity(0, n)},
                     dict(SOLVER_OPTIONS.get(solver, {})))
    mx = [ca.MX.sym(n, s.sparsity()) for n, s in zip(("q", "p_t", "R_t", "w"), (q, pt, Rt, w))]
    H_, g_, lo_, hi_, err = prep(*mx)
    x = conic(h=H_, g=g_, lbx=lo_, ubx=hi_)["x"]
    return ca.Function(f"ik_newton_{solver}", mx, [mx[0] + ca.fmin(ca.fmax(x, lo_), hi_), err],
                       ["q", "p_t", "R_t", "w"], ["q_next", "err"])


class _Seeds:
    """Random postures inside the limits and their poses, for restarts near a target."""

    def __init__(self, ik: ArmIK, n: int):
        lo, hi = ik.model.sample_range()
        self.q = np.random.default_rng(12345).uniform(lo, hi, size=(n, ik.n))
        poses = [ik.fk(q) for q in self.q]
        self.p = np.array([p for p, _ in poses])
        self.R = np.array([R for _, R in poses])

    def nearest(self, p: np.ndarray, R: np.ndarray | None, k: int) -> list[int]:
        d = np.sum((self.p - p) ** 2, axis=1)
        if R is not None:  # 3 - tr(RᵀR_i) = 2(1 - cos θ): a rotation distance
            d = d + ROT_WEIGHT * (3.0 - np.einsum("nij,ij->n", self.R, R))
        return [int(i) for i in np.argsort(d)[:k]]


def _solver_parts(ik: ArmIK) -> tuple[BufferedFunction, _Seeds]:
    parts: tuple[BufferedFunction, _Seeds] | None = getattr(ik, "_newton_parts", None)
    if parts is None:
        parts = (BufferedFunction(build_newton(ik, ik.solver)), _Seeds(ik, SEEDS))
        ik._newton_parts = parts  # type: ignore[attr-defined]  # built on first use, kept with the arm
    return parts


def solve_ik(ik: ArmIK, p_target: ArrayLike, R_target: ArrayLike | None = None, q0: ArrayLike | None = None,
             max_iters: int = 40, tol: float = 1e-5,
             rot_tol: float = 1e-5, max_restarts: int = 100, timeout: float = 0.005,
             rng: np.random.Generator | None = None) -> IKResult:
    """Solve fk(q) = (p_target, R_target) (position only if R_target is None).

    Args:
        ik: an ArmIK (its model, limits and solver plugin are used).
        p_target: position [m] (3,), base frame.
        R_target: rotation (3, 3), or None for a position-only solve.
        q0: start [rad] (n,); default ik.q_neutral. Clipped into the limits.
        max_iters: iterations per attempt.
        tol: position tolerance [m]; rot_tol: rotation tolerance [rad].
        max_restarts: restarts after the first attempt.
        timeout: wall-clock limit over all attempts [s] (TRAC-IK's default is 5 ms).
        rng: the fresh restarts' random source (default: seeded, so results repeat).
    """
    p_t = np.asarray(p_target, dtype=float)
    pose = R_target is not None
    R_t = nearest_rotation(np.asarray(R_target, dtype=float)) if pose else None
    rng = rng or np.random.default_rng(0)
    q = np.clip(ik.q_neutral if q0 is None else np.asarray(q0, dtype=float), ik.lower, ik.upper)
    f, seeds = _solver_parts(ik)
    sample = ik.model.sample_range()
    fq, fp, fR, fw = (f.inputs[n] for n in ("q", "p_t", "R_t", "w"))
    q_next, err = f.outputs["q_next"], f.outputs["err"]
    fp[:] = p_t
    fR.reshape(3, 3).T[:] = R_t if pose else np.eye(3)
    wr = ROT_WEIGHT if pose else 0.0
    fw[:] = (wr, LAMBDA0)
    rtol2 = rot_tol * rot_tol if pose else math.inf
    tol2 = tol * tol
    near = None
    start = time.perf_counter()
    iters, best = 0, (math.inf, 0.0, 0.0, q)
    for attempt in range(max_restarts + 1):
        prev, bad = math.inf, 0
        for _ in range(max_iters):
            fq[:] = q
            f()
            e2, r2 = err.tolist()
            total = e2 + wr * r2
            if total < best[0]:
                best = (total, e2, r2, q)
            if e2 <= tol2 and r2 <= rtol2:
                return IKResult(q.copy(), True, iters, math.sqrt(e2), math.sqrt(r2) if pose else 0.0, attempt)
            if total > 0.99 * prev:
                bad += 1
                if bad >= STALL:
                    break
            else:
                bad = 0
            prev = min(prev, total)
            iters += 1
            q = q_next.copy()
        if time.perf_counter() - start > timeout:
            break
        if near is None:
            near = seeds.nearest(p_t, R_t, NEAREST_SEEDS)
        q = seeds.q[near.pop(0)].copy() if near else rng.uniform(*sample)
    _, e2, r2, q = best
    return IKResult(q.copy(), False, iters, math.sqrt(e2), math.sqrt(r2) if pose else 0.0, attempt)
