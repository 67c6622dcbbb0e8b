"""`ArmIK`: one differential-IK step per control tick on one arm (PAPER.md §6), of any known robot or URDF.

Each tick solves one QP (afford/ik/qp.py) over the joint step dq [rad]: the position task
(weight w_p), the orientation as a soft task below it (w_o: the tool's approach axis only, yaw
free, for the nominal "approach axis down" and for an approach axis; the full rotation for an
R_target, except on an arm of fewer than six joints, which keeps only its approach axis and
works it in the position task's null space),
joint centring z = -k dt ∇H(q) (eq. 13) as a small regulariser w_c |dq - z|², joint position and
speed limits as hard bounds, and the state's rows A p <= b softly. With w_o = 0 and
w_c << w_p the step is eq. 14's J⁺e + (I - J⁺J) z up to a gap docs/ik.md derives. Every
command is checked (finite, inside the bounds, KKT residual) before it is returned.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from afford.command_limits import LIMIT_TOL, step_box
from afford.errors import IKError
from afford.ik.backend import Rows
from afford.ik.inputs import clean_rows, nearest_rotation, unit_axis
from afford.ik.kinematics import R_DOWN, Kinematics
from afford.ik.qp import TickQP
from afford.ik.robot import ArmModel, load_arm
from afford.ik.tolerances import ACTIVE_BOUND_TOL, FALLBACK_DAMPING
from afford.robots import DEFAULT_ROBOT

if TYPE_CHECKING:
    from afford.ik.solve import IKResult

FULL_POSE_JOINTS = 6  # an arm with fewer joints keeps only the approach axis of an R_target
DOWN = np.array([0.0, 0.0, -1.0])
BOUND_TOL = LIMIT_TOL  # [rad] a solver's result may exceed its box by the command check's slack (then clipped)
KKT_TOL = 1e-8  # [1] accepted KKT residual: dq's error <= KKT_TOL / w_c in the weakest direction
MAX_TASK_ERROR = 0.5  # [m] the position error one tick asks for is clamped to this length
DAMPING_FREE_ERROR = 0.01  # [m] a tick's error up to this (a hand at 1 m/s) is not damped
PREBUILT_ROWS = (0, 4, 6, 8)  # QP sizes built with the ArmIK (a funnel gives 4 rows, a region 6)


@dataclass(frozen=True)
class IKWeights:
    """Weights of the tick's QP.

    Attributes:
        position: w_p [1/m²], the position task.
        orientation: w_o [1/rad²], the soft orientation task (0: position only, as eq. 14).
        rotation_rate: the orientation task asks for at most this rotation per second [rad/s].
        centring: w_c [1/rad²], the regulariser towards z = -k ∇H; w_c/w_p sets eq. 14's gap.
        centring_gain: k per second [rad²/s]: z = -centring_gain · dt · ∇H(q).
        slack: quadratic weight of a row's slack [1/m²].
        slack_linear: linear weight of a row's slack [1/m] (an exact penalty above w_p·|e|).
        error_damping: [1/m²] the tick's w_c grows by w_p·error_damping·(|e| - DAMPING_FREE_ERROR)² (docs/ik.md): a
            target beyond the reach leaves the stretched arm still instead of swinging.
    """

    position: float = 1.0
    orientation: float = 1e-3
    rotation_rate: float = 1.0
    centring: float = 1e-4
    centring_gain: float = 1.0
    slack: float = 1e4
    slack_linear: float = 1e2
    error_damping: float = 30.0


@dataclass
class IKStats:
    """Counters over an ArmIK's life: ticks, and ticks that fell back to a safe command."""

    steps: int = 0
    fallbacks: int = 0
    solver_failures: int = 0
    bad_inputs: int = 0
    reasons: dict[str, int] = field(default_factory=dict)

    def count(self, reason: str) -> None:
        self.fallbacks += 1
        self.reasons[reason] = self.reasons.get(reason, 0) + 1


_OK = {"status": "ok"}  # last_step_info of a successful tick without keep_info (no per-tick dict)


class ArmIK:
    """Differential inverse kinematics for one arm, a CasADi conic QP per tick.

    Args:
        arm: "left" or "right" on a two-armed robot; ignored on a one-armed one.
        robot: a known robot's name (afford/robots/), or an ArmModel (e.g. `load_urdf_arm`'s).
        solver: the casadi conic plugin (default daqp: fastest and exact here, docs/ik.md).
        weights: the QP's weights.
        solver_options: plugin options merged over afford.ik.qp.SOLVER_OPTIONS.
        keep_info: fill `last_step_info` on successful ticks too (slows each tick).

    The plugin's own success flag is not read (fetching it is slow, and qrqp's can be wrong):
    every answer is checked by its bound violation and KKT residual instead.
    """

    def __init__(self, arm: str = "left", solver: str = "daqp", weights: IKWeights | None = None,
                 solver_options: dict[str, Any] | None = None, keep_info: bool = False,
                 robot: str | ArmModel = DEFAULT_ROBOT):
        self.model = robot if isinstance(robot, ArmModel) else load_arm(arm, robot)
        self.arm = self.model.arm or arm
        self.n = self.model.n
        self.kin = Kinematics(self.model)
        self.weights = w = weights or IKWeights()
        self.solver, self.solver_options, self.keep_info = solver, solver_options, keep_info
        self.joint_names = self.model.joint_names
        self.lower, self.upper, self.vmax = self.model.lower, self.model.upper, self.model.vmax
        self.q_neutral = self.model.home.copy()
        self.R_nominal = R_DOWN.copy()
        self.stats = IKStats()
        self.last_step_info: dict[str, Any] = {}
        self._w_axis = np.array([w.position, 0.0, w.orientation, w.centring, w.centring_gain])
        self._w_full = np.array([w.position, w.orientation, 0.0, w.centring, w.centring_gain])
        self._qps: dict[int, TickQP] = {}
        # Built now so no tick pays for a build: exact sizes for a funnel's 4 rows
        # and a region's 6 (a smaller QP is faster), 8 for any other count up to 8; more
        # rows build a padded QP (16, 32, ...) on first use.
        for m in PREBUILT_ROWS:
            self._build(m)

    def fk(self, q: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Tool position [m] (3,) and rotation (3, 3) in the base frame (copies).

        With the Jacobian: a `step` from this q (the supervisor's next tick) reuses both.
        """
        p, R, _ = self.kin.fk_jacobian(np.asarray(q, dtype=float))
        return p.copy(), R.copy()

    def jacobian(self, q: ArrayLike) -> np.ndarray:
        """The (6, n) tool Jacobian in base axes (linear rows first) [m/rad; rad/rad]."""
        J: np.ndarray = self.kin.fk_jacobian(np.asarray(q, dtype=float))[2].copy()
        return J

    def _qp(self, m: int) -> TickQP:
        qp = self._qps.get(m)
        if qp is not None:
            return qp
        cap = 8 if m <= 8 else 1 << (m - 1).bit_length()  # padded: unused rows are 0 <= inf
        qp = self._qps.get(cap)
        if qp is None:
            qp = self._build(cap)
        return qp

    def _build(self, m: int) -> TickQP:
        w = self.weights
        qp = self._qps[m] = TickQP(m, self.solver, self.lower, self.upper, self.vmax,
                                   e_max=MAX_TASK_ERROR, slack_weight=w.slack,
                                   slack_linear=w.slack_linear, rotation_rate=w.rotation_rate,
                                   approach=self.model.approach,
                                   project_orientation=self.n < FULL_POSE_JOINTS, options=self.solver_options)
        return qp

    def step_bounds(self, q: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """The hard box on dq [rad]: position limits and |dq| <= vmax dt (`afford.command_limits.step_box`).

        A q outside its range (by more than a tick) gets a box moving it back at full speed;
        the supervisor's output check accepts that motion (never one further out).
        """
        return step_box(self.lower, self.upper, self.vmax, q, dt)

    def step(self, q: ArrayLike, p_target: ArrayLike, R_target: ArrayLike | None = None,
             dt: float = 0.01, rows: Rows | None = None, axis: ArrayLike | None = None) -> np.ndarray:
        """One tick: the next joint command [rad] (n,), finite and inside the step's box.

        Args:
            q: the current joints [rad] (n,).
            p_target: the gripper position wanted [m] (3,), base frame.
            R_target: the tool rotation wanted (3, 3), a soft task (on an arm of fewer than six
                joints, only its approach axis). None: the tool's approach axis points along
                -axis, yaw free; with axis None too, straight down.
            dt: the tick [s]; the speed limit allows |dq| <= vmax dt.
            rows: optional (A (m, 3), b (m,)): keep A p <= b (soft, large weight) through the
                linearisation A (p + J_p dq) <= b.
            axis: an approach axis (3,), out of the object: the tool's approach axis points along -axis.

        Raises:
            IKError: only when q itself is not n finite numbers (no safe command exists).
        """
        qa = np.asarray(q, dtype=float)
        if qa.shape != (self.n,):
            raise IKError(f"joint state must be {self.n} finite numbers, got {qa!r}")
        self.stats.steps += 1
        try:
            return self._step(qa, p_target, R_target, dt, rows, axis)
        except IKError:
            raise
        except Exception as exc:  # never raise in the loop: hold, and say why
            self.stats.count(f"exception: {type(exc).__name__}")
            self.last_step_info = {"status": "fallback", "reason": repr(exc)}
            return self._safe_hold(qa, dt)

    def _safe_hold(self, q: np.ndarray, dt: float) -> np.ndarray:
        """Stay put, or, if q is outside its range, move back towards it at full speed."""
        try:
            if math.isfinite(dt) and dt > 0:
                lo, hi = self.step_bounds(q, float(dt))
                held: np.ndarray = q + np.clip(0.0, lo, hi)
                return held
        except (TypeError, ValueError):
            pass
        held = q.copy()
        return held

    def _hold(self, q: np.ndarray, dt: float, reason: str) -> np.ndarray:
        self.stats.bad_inputs += 1
        self.stats.count(reason)
        self.last_step_info = {"status": "fallback", "reason": reason}
        return self._safe_hold(q, dt)

    def _step(self, q: np.ndarray, p_target: Any, R_target: Any, dt: Any, rows: Any, axis: Any) -> np.ndarray:
        # the arguments are untrusted (any caller's objects): each is checked before use
        try:
            dt = float(dt)
        except (TypeError, ValueError):
            return self._hold(q, math.nan, "dt not a number")
        if not (math.isfinite(dt) and dt > 0):
            return self._hold(q, dt, "dt not positive")
        # Finiteness of q and p_target is checked only when a tick fails its certificate: a NaN
        # or inf in either always does (it reaches x or Σx), and the common tick skips the check.
        p_target = np.asarray(p_target, dtype=float)
        if p_target.shape != (3,):
            return self._hold(q, dt, "bad p_target")
        if R_target is not None:
            R_target = np.asarray(R_target, dtype=float)
            if R_target.shape != (3, 3) or not np.isfinite(R_target).all():
                return self._hold(q, dt, "bad R_target")
            if self.n < FULL_POSE_JOINTS:  # too few joints for a full rotation: keep its approach axis
                axis, R_target = -(nearest_rotation(R_target) @ self.model.approach), None
        elif axis is not None:
            axis = unit_axis(axis)
            if axis is None:
                return self._hold(q, dt, "bad axis")
        (A, b), dropped = clean_rows(rows)
        if dropped:
            self.stats.bad_inputs += 1
        qp = self._qp(len(b))
        p, R, J = self.kin.fk_jacobian(q)
        qp.q[:] = q
        qp.dt[0] = dt
        qp.J[:] = J
        qp.p[:] = p
        qp.R[:] = R
        qp.p_target[:] = p_target
        if R_target is not None:
            qp.R_target[:] = nearest_rotation(R_target)
            qp.w[:] = self._w_full
        else:
            qp.axis[:] = DOWN if axis is None else -axis
            qp.w[:] = self._w_axis
        # damping that grows with the error asked for (Levenberg-Marquardt): a target beyond the
        # reach would otherwise make a stretched, near-singular arm swing between two postures
        excess = min(math.dist(p_target, p), MAX_TASK_ERROR) - DAMPING_FREE_ERROR
        if excess > 0.0:
            qp.w[3] += self.weights.position * self.weights.error_damping * excess * excess
        if qp.m:
            k = len(b)
            qp.A[:k] = A
            qp.A[k:] = 0.0
            qp.b[:k] = b
            qp.b[k:] = np.inf
        qp()
        viol, total, kkt = qp.check.tolist()
        if viol <= BOUND_TOL and kkt <= KKT_TOL and math.isfinite(total):
            q_next: np.ndarray = qp.q_next.copy()
            if self.keep_info:
                dq = q_next - q
                lo, hi = self.step_bounds(q, dt)
                self.last_step_info = {"status": "ok", "solver": self.solver, "cost": qp.cost, "kkt": kkt,
                                       "violation": viol, "slack": qp.x[self.n:self.n + len(b)].copy(),
                                       "active_lower": np.flatnonzero(dq <= lo + ACTIVE_BOUND_TOL),
                                       "active_upper": np.flatnonzero(dq >= hi - ACTIVE_BOUND_TOL)}
            else:
                self.last_step_info = _OK
            return q_next
        return self._solver_failed(q, dt, qp, viol, total, kkt)

    def _solver_failed(self, q: np.ndarray, dt: float, qp: TickQP, viol: float, total: float,
                       kkt: float) -> np.ndarray:
        """The damped-least-squares position step clipped into the box (or hold, if not finite)."""
        if not np.isfinite(q).all():
            raise IKError(f"joint state must be {self.n} finite numbers, got {q!r}")
        if not np.isfinite(qp.p_target).all():
            return self._hold(q, dt, "bad p_target")
        self.stats.solver_failures += 1
        if not math.isfinite(total):
            reason = "not finite"
        else:
            reason = "bounds violated" if viol > BOUND_TOL else "not optimal (KKT)"
        self.stats.count(f"solver: {reason}")
        self.last_step_info = {"status": "fallback", "reason": reason, "kkt": kkt, "violation": viol}
        try:
            Jp = qp.J[:3]
            e = qp.p_target - qp.p
            n = float(np.linalg.norm(e))
            if n > MAX_TASK_ERROR:
                e *= MAX_TASK_ERROR / n
            lo, hi = self.step_bounds(q, dt)
            q_safe: np.ndarray = q + np.clip(Jp.T @ np.linalg.solve(Jp @ Jp.T + FALLBACK_DAMPING * np.eye(3), e),
                                             lo, hi)
            if np.isfinite(q_safe).all():
                return q_safe
        except (np.linalg.LinAlgError, ValueError):
            pass
        return self._safe_hold(q, dt)

    def solve(self, p_target: ArrayLike, R_target: ArrayLike | None = None, q0: ArrayLike | None = None,
              **kwargs: Any) -> IKResult:
        """Iterate steps to convergence from q0 (default q_neutral): `afford.ik.solve.solve_ik`."""
        from afford.ik.solve import solve_ik

        return solve_ik(self, p_target, R_target, q0, **kwargs)
