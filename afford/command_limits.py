"""An arm's joint limits per control tick: the step a command may take, and the check it passes.

One rule for everyone who makes or checks a joint command: the IK builds its step inside
`step_box`; the supervisor lets a command leave only if `CommandLimits.accepts` it; the live
loop's audit, the replay and the bench count the ticks it refuses (`CommandLimits.broken`
batches the test).
"""

from __future__ import annotations

from typing import Any

import numpy as np

LIMIT_TOL = 1e-9  # [rad] a command may pass a position limit, or the speed limit, by this much
SPEED_RTOL = 1e-6  # [1] relative slack on the speed limit vmax·dt (float rounding of dt)


def step_box(lower: np.ndarray, upper: np.ndarray, vmax: np.ndarray, q: np.ndarray,
             dt: float) -> tuple[np.ndarray, np.ndarray]:
    """The box (lo, hi) [rad] a step dq from q may take: position limits and |dq| <= vmax dt.

    A joint outside its range (by more than a tick) gets a box moving it back at full speed;
    every q + dq in the box passes `CommandLimits.accepts` (it allows that motion, never one
    further out).
    """
    vdt = vmax * dt
    return np.clip(lower - q, -vdt, vdt), np.clip(upper - q, -vdt, vdt)


class CommandLimits:
    """An arm's joint limits for one control period, with their slack, tested in one go.

    Args:
        lower, upper: joint position limits (n,) [rad].
        vmax: joint speed limits (n,) [rad/s].
        dt: control period [s].
    """

    def __init__(self, lower: Any, upper: Any, vmax: Any, dt: float):
        eps = LIMIT_TOL
        self.lower: np.ndarray = np.asarray(lower, dtype=float) - eps
        self.upper: np.ndarray = np.asarray(upper, dtype=float) + eps
        self.step: np.ndarray = np.asarray(vmax, dtype=float) * dt * (1 + SPEED_RTOL) + eps

    def _within(self, q: np.ndarray, q_now: np.ndarray) -> np.ndarray:
        """Per joint (and per row of a stack), whether q may follow q_now.

        A joint already beyond a limit (a q0 outside them) may stay where it is or move back
        towards the range (`step_box` drives it back at full speed), never further out.
        Comparisons with NaN are false and the limits are finite, so a non-finite q fails.
        """
        d = q - q_now
        within: np.ndarray = ((q >= np.minimum(self.lower, q_now)) & (q <= np.maximum(self.upper, q_now))
                              & (d <= self.step) & (d >= -self.step))
        return within

    def accepts(self, q: Any, q_now: np.ndarray) -> bool:
        """Whether `q` may follow `q_now`: one vector test per tick."""
        try:
            q = np.asarray(q, dtype=float)
        except (TypeError, ValueError, OverflowError):
            return False
        if q.shape != q_now.shape:
            return False
        return bool(self._within(q, q_now).all())

    def broken(self, qs: Any, q_before: np.ndarray) -> np.ndarray:
        """For commands qs (ticks, n) following q_before (n,): which ones `accepts` refuses (bool (ticks,))."""
        qs = np.asarray(qs, dtype=float)
        prev = np.vstack((q_before, qs[:-1]))
        refused: np.ndarray = np.logical_not(self._within(qs, prev).all(axis=1))
        return refused
