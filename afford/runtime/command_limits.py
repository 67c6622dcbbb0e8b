"""The last check before a joint command leaves: finite, within position and speed limits."""

from __future__ import annotations

from typing import Any

import numpy as np

LIMIT_TOL = 1e-9  # [rad] a command may pass a position limit, or the speed limit, by this much
SPEED_RTOL = 1e-6  # [1] relative slack on the speed limit vmax·dt (float rounding of dt)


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

    def accepts(self, q: Any, q_now: np.ndarray) -> bool:
        """Whether `q` may follow `q_now`: one vector test per tick.

        A joint already beyond a limit (a q0 outside them) may stay where it is or move back
        towards the range (afford.ik's box drives it back at full speed), never further out.
        Comparisons with NaN are false and the limits are finite, so one `all` also
        rejects non-finite commands.
        """
        try:
            q = np.asarray(q, dtype=float)
        except (TypeError, ValueError, OverflowError):
            return False
        if q.shape != q_now.shape:
            return False
        d = q - q_now
        return bool(((q >= np.minimum(self.lower, q_now)) & (q <= np.maximum(self.upper, q_now))
                     & (d <= self.step) & (d >= -self.step)).all())
