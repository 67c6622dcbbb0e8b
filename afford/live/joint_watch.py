"""The watchdog on the robot's measured joints: do they follow the commands, inside the limits?

Baxter's joint position mode moves each joint towards the newest command at most at
speed ratio x its speed limit. The watch runs that follower (the model) on the commands it
was told were sent. A position-mode arm lies, per joint, between the model (the slowest
arm that still keeps up) and the newest command (an arm that jumps there, as the sim robot
does), give or take what the model cannot know: the commands' and states' way over the link
and the controller's ramp (TRACK_LATENCY at the model's speed) and its settling error
(TRACK_TOLERANCE). Outside that band for TRACK_TICKS ticks in a row, or a measured joint
beyond its limits by more than LIMIT_MARGIN, the watch says why; the loop then holds the
arm and ends the session as "robot lost".
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

# [s] how far behind the model a following arm may be: rosbridge's command queue holds up
# to 0.1 s of commands, a joint state may wait a tick or two on its way back, and Baxter's
# controller ramps up to its speed (about 0.1 s) instead of starting at it
TRACK_LATENCY = 0.25
TRACK_TOLERANCE = 0.05  # [rad] position control settles near its target, not on it; gravity and cables add some
TRACK_TICKS = 10  # one late or torn state (a tick) is not a lost robot; ten in a row (0.1 s) are
LIMIT_MARGIN = 0.02  # [rad] a controller's overshoot at a limit; beyond that the reading or the arm is wrong


class JointWatch:
    """Checks each measured joint state against the commands sent so far and the limits."""

    def __init__(self, q0: np.ndarray, lower: np.ndarray, upper: np.ndarray, vmax: np.ndarray,
                 names: Sequence[str], *, speed_ratio: float = 1.0, latency: float = TRACK_LATENCY,
                 tolerance: float = TRACK_TOLERANCE, ticks: int = TRACK_TICKS, track: bool = True):
        """q0: the measured start [rad]; speed_ratio: the robot's (Baxter's position mode);
        track: False when nothing is sent (a dry run), so only the limits are checked."""
        self._model = np.array(q0, dtype=float)
        self._cmd = self._model.copy()
        self._speed = float(speed_ratio) * np.asarray(vmax, dtype=float)  # [rad/s]
        self.bound = tolerance + latency * self._speed  # [rad] the band's width beyond model and command
        self._lower = np.asarray(lower, dtype=float) - LIMIT_MARGIN
        self._upper = np.asarray(upper, dtype=float) + LIMIT_MARGIN
        self._names = tuple(names)
        self._ticks, self._track = int(ticks), track
        self._t: float | None = None
        self.off_for = 0  # ticks in a row outside the band

    def sent(self, q: np.ndarray) -> None:
        """The command that just left for the robot."""
        self._cmd = np.asarray(q, dtype=float)

    def check(self, t: float, q: np.ndarray) -> str:
        """Why the state `q` measured at `t` [s] means the robot is lost, or "" if it does not."""
        q = np.asarray(q, dtype=float)
        beyond = (q < self._lower) | (q > self._upper)
        if beyond.any():
            j = int(np.argmax(beyond))
            lo, hi = self._lower[j] + LIMIT_MARGIN, self._upper[j] - LIMIT_MARGIN
            return (f"the measured {self._names[j]} = {q[j]:.3f} rad is beyond its limits "
                    f"[{lo:.3f}, {hi:.3f}] by more than {LIMIT_MARGIN} rad")
        if not self._track:
            return ""
        elapsed = 0.0 if self._t is None else t - self._t
        self._t = t
        step = self._speed * elapsed
        self._model += np.clip(self._cmd - self._model, -step, step)
        near = np.minimum(self._model, self._cmd) - self.bound
        far = np.maximum(self._model, self._cmd) + self.bound
        off = np.maximum(near - q, q - far)  # [rad] > 0: outside the band
        if off.max() <= 0.0:
            self.off_for = 0
            return ""
        self.off_for += 1
        if self.off_for < self._ticks:
            return ""
        j = int(np.argmax(off))
        return (f"the measured {self._names[j]} is {abs(q[j] - self._cmd[j]):.3f} rad from its command "
                f"for {self.off_for} ticks (an arm following it stays within {self.bound[j]:.3f} rad of "
                "its speed-limited path)")
