"""The differential-IK quadratic programme of one tick, built once as a CasADi Function.

Decision variables x = [dq (n); s (m)]: the joint step [rad or m] and one slack per constraint
row [m]. One `casadi.Function` holds the whole tick: the QP's matrices from the Jacobian (SX),
the `casadi.conic` solve (fixed sparsity: dense n x n joint block, diagonal slack block), an
optimality certificate (KKT residual, bound violation) and the clipped command. It is called
through `Function.buffer()` on numpy arrays it reads and writes in place, so a tick pays no
numpy -> DM conversion.

    min ½ w_p |J_p dq - e_p|² + ½ w_o |J_o dq - e_o|² + ½ w_c |dq - z|² + Σ (½ w_s s² + w_l s)
    s.t. lo <= dq <= hi,  Â (p + J_p dq) - s <= b̂,  s >= 0
    lo = clip(lower - q, -vmax dt, vmax dt), hi = clip(upper - q, -vmax dt, vmax dt)
    z = -k dt ∇H(q) (eq. 13), e_p = p_t - p clamped to |e_p| <= e_max, Â, b̂ rows of unit length

A continuous joint (lower -inf, upper +inf) has no position bound and no centring term.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import casadi as ca
import numpy as np

from afford.ik.chain import rotation_log
from afford.ik.tolerances import NORM_FLOOR, PARALLEL_SIN

PREP_OUTPUTS = ("h", "g", "a", "uba", "lbx", "ubx", "lo", "hi")  # build_tick's prep, in this order
BIG = 1e6  # caps an infinite distance to a bound inside the complementarity measure
NULL_SPACE_DAMPING = 1e-6  # [m²] J_p⁺ = J_pᵀ (J_p J_pᵀ + this I)⁻¹ in the null-space projector

# Per-plugin options: quiet, never raising (the certificate judges); tolerances at their defaults
# except daqp's primal one (at 1e-6 it let a bound slip by 5e-6 rad, docs/ik.md).
DAQP_PRIMAL_TOL = 1e-10
SOLVER_OPTIONS: dict[str, dict[str, Any]] = {
    "daqp": {"error_on_fail": False, "daqp": {"primal_tol": DAQP_PRIMAL_TOL}},
    "qpoases": {"printLevel": "none", "sparse": False, "error_on_fail": False},
    "osqp": {"osqp": {"verbose": False}, "error_on_fail": False},
    "proxqp": {"error_on_fail": False},
    "hpipm": {"error_on_fail": False},
    "qrqp": {"print_iter": False, "print_header": False, "print_info": False, "error_on_fail": False},
    "piqp": {"error_on_fail": False},
    "highs": {"highs": {"output_flag": False}, "error_on_fail": False},
}


def gram(M: ca.SX) -> ca.SX:
    """MᵀM with each product below the diagonal shared with its mirror (symmetric by construction)."""
    n = M.shape[1]
    cols = [M[:, j] for j in range(n)]
    H = ca.SX(n, n)
    for i in range(n):
        for j in range(i, n):
            H[i, j] = H[j, i] = ca.dot(cols[i], cols[j])
    return H


class TickInputs(NamedTuple):
    """The tick's inputs, by name (SX symbols in `build_tick`, numpy buffers in `TickQP`)."""

    q: Any
    dt: Any
    J: Any
    p: Any
    p_target: Any
    R: Any
    R_target: Any
    axis: Any
    A: Any
    b: Any
    w: Any


class TickOutputs(NamedTuple):
    """The tick's outputs, by name (see `build_tick`)."""

    q_next: Any
    x: Any
    check: Any
    cost: Any


class TickExpressions(NamedTuple):
    """`_tick_expressions`' result: the symbols, the QP's data and the step's box, as SX."""

    inputs: TickInputs
    qp: dict[str, ca.SX]  # h, g, a, uba, lbx, ubx: casadi.conic's names
    lo: ca.SX
    hi: ca.SX


def tool_axis(R: ca.SX, approach: Any) -> ca.SX:
    """R @ approach: the tool's approach axis in base axes (a column of R when it is a unit axis)."""
    a = np.asarray(approach, dtype=float)
    k = int(np.argmax(np.abs(a)))
    if abs(a[k]) == 1.0 and np.count_nonzero(a) == 1:
        return R[:, k] if a[k] > 0 else -R[:, k]
    return R @ ca.DM(a)


def centring_terms(lower: np.ndarray, upper: np.ndarray) -> tuple[ca.DM, ca.DM]:
    """(mid, span²) of eq. 13's H per joint; a joint without limits gets mid 0 and span² inf (no term)."""
    bounded = np.isfinite(lower) & np.isfinite(upper)
    lo, hi = np.where(bounded, lower, 0.0), np.where(bounded, upper, 0.0)
    span = hi - lo
    return ca.DM(0.5 * (hi + lo)), ca.DM(np.where(bounded, span * span, np.inf))


def _tick_expressions(m: int, lower: np.ndarray, upper: np.ndarray, vmax: np.ndarray, e_max: float,
                      w_s: float, w_l: float, w_max: float, approach: Any,
                      project_orientation: bool = False) -> TickExpressions:
    """Symbols and the QP's data as SX."""
    n = len(lower)
    q, dt = ca.SX.sym("q", n), ca.SX.sym("dt")
    J, p, pt = ca.SX.sym("J", 6, n), ca.SX.sym("p", 3), ca.SX.sym("p_target", 3)
    R, R_t, z_t = ca.SX.sym("R", 3, 3), ca.SX.sym("R_target", 3, 3), ca.SX.sym("axis", 3)
    A, b, w = ca.SX.sym("A", m, 3), ca.SX.sym("b", m), ca.SX.sym("w", 5)
    wp, wo, wa, wc, k = w[0], w[1], w[2], w[3], w[4]
    Jp, Jo = J[:3, :], J[3:, :]
    Jo_task = Jo
    if project_orientation:  # too few joints for both: the orientation moves only what keeps the position
        Jo_task = Jo @ (ca.DM.eye(n) - Jp.T @ ca.solve(Jp @ Jp.T + NULL_SPACE_DAMPING * ca.DM.eye(3), Jp))
    # Axis task: turn the tool's approach axis z_g onto z_t by the shortest rotation, yaw left free.
    z_g = tool_axis(R, approach)
    c = ca.cross(z_g, z_t)
    s_, cos_ = ca.norm_2(c), ca.dot(z_g, z_t)
    # Antiparallel axes: cross() vanishes, so turn about any axis perpendicular to z_g.
    alt = ca.cross(z_g, ca.if_else(ca.fabs(z_g[0]) < 0.9, ca.DM([1, 0, 0]), ca.DM([0, 1, 0])))
    c = ca.if_else(s_ > PARALLEL_SIN, c / ca.fmax(s_, NORM_FLOOR),
                   alt / ca.fmax(ca.norm_2(alt), NORM_FLOOR) * (cos_ < 0))
    e_a = ca.atan2(s_, cos_) * c
    e = pt - p
    e = e * ca.fmin(1.0, e_max / ca.fmax(ca.norm_2(e), NORM_FLOOR))
    lo_, hi_ = ca.DM(lower), ca.DM(upper)
    mid, span2 = centring_terms(lower, upper)
    z = -k * dt * (q - mid) / span2
    # The orientation tasks ask for at most w_max·dt per tick, so they never crowd out the position.
    rot_cap = w_max * dt
    e_a = e_a * ca.fmin(1.0, rot_cap / ca.fmax(ca.norm_2(e_a), NORM_FLOOR))
    e_o, _ = rotation_log(R_t @ R.T)  # the full rotation error (used when w_o > 0)
    e_oc = e_o * ca.fmin(1.0, rot_cap / ca.fmax(ca.norm_2(e_o), NORM_FLOOR))
    # Both orientation forms in one term (one of w_o, w_a is 0 in a tick): W = w_o I + w_a W_a, and
    # W e_a = w_a e_a since e_a ⊥ z_g. H = MᵀM + w_c I with M = [√w_p J_p; √W J_o], √W from W's
    # eigenvalues (w_o along z_g, w_o + w_a across), built as a Gram matrix: half the products.
    zz = z_g @ z_g.T
    sqrt_w = ca.sqrt(wo + wa) * (ca.DM.eye(3) - zz) + ca.sqrt(wo) * zz
    M = ca.vertcat(ca.sqrt(wp) * Jp, sqrt_w @ Jo_task)
    Hq = gram(M) + wc * ca.DM.eye(n)
    gq = -(wp * (Jp.T @ e) + Jo_task.T @ (wo * e_oc + wa * e_a) + wc * z)
    vdt = ca.DM(vmax) * dt  # the step box, afford.command_limits.step_box in SX
    lo = ca.fmin(ca.fmax(lo_ - q, -vdt), vdt)
    hi = ca.fmin(ca.fmax(hi_ - q, -vdt), vdt)
    if m:
        norms = ca.fmax(ca.sqrt(ca.sum2(A * A)), NORM_FLOOR)
        An = A / ca.repmat(norms, 1, 3)
        a = ca.horzcat(An @ Jp, -ca.DM.eye(m))
        uba = b / norms - An @ p
        H = ca.diagcat(Hq, w_s * ca.DM.eye(m))
        g = ca.vertcat(gq, w_l * ca.DM.ones(m))
        lbx, ubx = ca.vertcat(lo, ca.DM.zeros(m)), ca.vertcat(hi, ca.inf * ca.DM.ones(m))
    else:
        a, uba, H, g, lbx, ubx = ca.SX(0, n), ca.SX(0, 1), Hq, gq, lo, hi
    inputs = TickInputs(q=q, dt=dt, J=J, p=p, p_target=pt, R=R, R_target=R_t, axis=z_t, A=A, b=b, w=w)
    return TickExpressions(inputs, dict(h=H, g=g, a=a, uba=uba, lbx=lbx, ubx=ubx), lo, hi)


def _certificate(m: int, nv: int, sp: dict[str, ca.Sparsity]) -> ca.Function:
    """SX: the QP's answer -> (q_next, check); one call node instead of many MX ones.

    A convex QP's point is optimal iff primal feasibility, stationarity and complementarity
    hold; this measures them from the plugin's x and multipliers, trusting nothing else.
    """
    n = nv + m
    h, a = ca.SX.sym("h", sp["h"]), ca.SX.sym("a", sp["a"])
    g, uba, lbx, ubx = ca.SX.sym("g", n), ca.SX.sym("uba", m), ca.SX.sym("lbx", n), ca.SX.sym("ubx", n)
    x, lam_x, lam_a = ca.SX.sym("x", n), ca.SX.sym("lam_x", n), ca.SX.sym("lam_a", m)
    q, lo, hi = ca.SX.sym("q", nv), ca.SX.sym("lo", nv), ca.SX.sym("hi", nv)

    def cap(d: ca.SX) -> ca.SX:  # distances to infinite bounds
        return ca.fmin(d, BIG)

    ax = a @ x
    viol = ca.mmax(ca.vertcat(lbx - x, x - ubx, ax - uba, 0))
    stat = ca.sum1(ca.fabs(h @ x + g + a.T @ lam_a + lam_x))
    comp = ca.sum1(ca.fmax(lam_x, 0) * cap(ubx - x) + ca.fmax(-lam_x, 0) * cap(x - lbx))
    if m:
        comp += ca.sum1(ca.fmax(lam_a, 0) * cap(uba - ax) + ca.fmax(-lam_a, 0))
    q_next = q + ca.fmin(ca.fmax(x[:nv], lo), hi)
    check = ca.vertcat(viol, ca.sum1(x), stat + comp)
    return ca.Function("ik_certificate", [h, g, a, uba, lbx, ubx, x, lam_x, lam_a, q, lo, hi], [q_next, check])


def build_tick(m: int, solver: str, lower: np.ndarray, upper: np.ndarray, vmax: np.ndarray,
               e_max: float = 0.5, slack_weight: float = 1e4, slack_linear: float = 1e2,
               rotation_rate: float = 1.0, approach: tuple[float, ...] | np.ndarray = (0.0, 0.0, 1.0),
               project_orientation: bool = False, options: dict[str, Any] | None = None) -> tuple[ca.Function, ca.Function]:
    """The tick as one Function: (q, dt, J, p, p_target, R, R_target, axis, A, b, w) -> (q_next, x, check, cost).

    Returns (tick, prep): prep maps the same inputs to the QP's data (h, g, a, uba, lbx,
    ubx, lo, hi), for checking a plugin's answer against another solver.

    Orientation: w_o |J_o dq - e_o|² (e_o = log(R_target Rᵀ), the full rotation error) and
    w_a |J_o dq - e_a|²_W (the tool's approach axis R a onto `axis`, W = I - z zᵀ leaves yaw
    free); w = (w_p, w_o, w_a, w_c, k).

    Args:
        m: soft constraint rows (0: none). Unused rows: A = 0, b = +inf.
        solver: a casadi conic plugin.
        lower, upper, vmax: the joints' limits [rad], [rad/s] (n each; +-inf: a continuous joint).
        e_max: the longest position error one tick asks for [m].
        rotation_rate: the orientation tasks ask for at most this rotation per second [rad/s].
        slack_weight, slack_linear: a row slack's quadratic [1/m²] and linear [1/m] weights.
        approach: the tool axis (tool frame, unit) the axis task turns.
        project_orientation: the orientation tasks act in the position task's null space,
            J_o (I - J_p⁺ J_p), so they cannot pull the position (an arm of fewer than six joints).
        options: plugin options merged over SOLVER_OPTIONS.

    Outputs: q_next = q + clip(dq, lo, hi);
    x = [dq; s] as solved; check = (bound and row violation [rad|m], Σx (NaN/inf shows),
    KKT residual: stationarity plus complementarity, summed so a NaN shows); cost.
    """
    n = len(lower)
    ex = _tick_expressions(m, lower, upper, vmax, e_max, slack_weight, slack_linear, rotation_rate, approach,
                           project_orientation)
    ins, names = list(ex.inputs), list(TickInputs._fields)
    data = dict(ex.qp, lo=ex.lo, hi=ex.hi)
    prep = ca.Function("ik_prep", ins, [data[k] for k in PREP_OUTPUTS], names, list(PREP_OUTPUTS))
    opts = dict(SOLVER_OPTIONS.get(solver, {}))
    opts.update(options or {})
    sp = {"h": ca.Sparsity.dense(n, n) if not m else ca.diagcat(ca.Sparsity.dense(n, n), ca.Sparsity.diag(m)),
          "a": ca.Sparsity(0, n) if not m else ca.horzcat(ca.Sparsity.dense(m, n), ca.Sparsity.diag(m))}
    conic = ca.conic("ik_qp", solver, sp, opts)

    post = _certificate(m, n, sp)
    mx = [ca.MX.sym(n, s.sparsity()) for n, s in zip(names, ins)]
    d = prep.call(dict(zip(names, mx)))
    h, a = d["h"], d["a"]
    if prep.sparsity_out("h") != sp["h"]:
        h = ca.project(h, sp["h"])
    if prep.sparsity_out("a") != sp["a"]:
        a = ca.project(a, sp["a"])
    sol = conic(h=h, g=d["g"], a=a, lba=-ca.inf, uba=d["uba"], lbx=d["lbx"], ubx=d["ubx"])
    q_next, check = post(h, d["g"], a, d["uba"], d["lbx"], d["ubx"], sol["x"], sol["lam_x"], sol["lam_a"],
                         mx[0], d["lo"], d["hi"])
    x = sol["x"]
    tick = ca.Function(f"ik_tick_{solver}_{m}", mx, list(TickOutputs(q_next, x, check, sol["cost"])),
                       names, list(TickOutputs._fields))
    return tick, prep


class TickQP:
    """`build_tick`'s Function bound to numpy arrays: write the inputs, call, read the outputs.

    Attributes (numpy views the caller writes): q, dt, J (6, n), p, p_target, R (3, 3), R_target (3, 3),
    axis, A (m, 3), b (m,), w (w_p, w_o, w_a, w_c, k). Read: q_next, x, check, cost.
    """

    def __init__(self, m: int, solver: str, lower: np.ndarray, upper: np.ndarray, vmax: np.ndarray,
                 **kwargs: Any):
        self.m, self.solver, self.n = m, solver, len(lower)
        self.function, self.prep = build_tick(m, solver, lower, upper, vmax, **kwargs)
        bound = self._bound = BufferedFunction(self.function)
        self._eval, self.inputs = bound._eval, bound.inputs
        ins = TickInputs(**bound.inputs)
        self.q, self.dt, self.p, self.p_target, self.axis, self.b, self.w = (
            ins.q, ins.dt, ins.p, ins.p_target, ins.axis, ins.b, ins.w)
        self.J = ins.J.reshape(self.n, 6).T  # column-major storage: a transposed C view
        self.R = ins.R.reshape(3, 3).T
        self.R_target = ins.R_target.reshape(3, 3).T
        self.A = ins.A.reshape(3, m).T
        outs = TickOutputs(**bound.outputs)
        self.q_next, self.x, self.check, self._cost = outs.q_next, outs.x, outs.check, outs.cost

    def __call__(self) -> None:
        """Solve with the numbers now in the input arrays."""
        self._eval()

    @property
    def cost(self) -> float:
        return float(self._cost[0])


class BufferedFunction:
    """A casadi Function bound to numpy arrays through `Function.buffer()`.

    `inputs` and `outputs` map the Function's own input and output names to their arrays.
    """

    def __init__(self, function: ca.Function):
        self.function = function
        self._buf, self._eval = function.buffer()
        self.inputs = {function.name_in(i): np.zeros(function.nnz_in(i)) for i in range(function.n_in())}
        self.outputs = {function.name_out(i): np.zeros(function.nnz_out(i)) for i in range(function.n_out())}
        # casadi's stubs want (i, buffer, size) and a bytes-like Buffer; memoryview carries its size
        for i, arr in enumerate(self.inputs.values()):
            self._buf.set_arg(i, memoryview(arr))  # type: ignore[call-arg, arg-type]
        for i, arr in enumerate(self.outputs.values()):
            self._buf.set_res(i, memoryview(arr))  # type: ignore[call-arg, arg-type]

    def __call__(self) -> None:
        self._eval()
