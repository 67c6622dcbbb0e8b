"""The watchdog on the robot's measured joints: do they follow the commands, inside the limits?

A joint position mode (the paper's robot's, a ROS position controller's) moves each joint
towards the newest command at most at speed ratio x its speed limit. The watch runs that follower (the model) on the commands it
was told were sent. A position-mode arm lies, per joint, between the model (the slowest
arm that still keeps up) and the newest command (an arm that jumps there, as the sim robot
does), give or take what the model cannot know: the commands' and states' way over the link
and the controller's ramp (TRACK_LATENCY at the model's speed) and its settling error
(TRACK_TOLERANCE). Outside that band for TRACK_TICKS ticks in a row, or a measured joint
beyond its limits by more than LIMIT_MARGIN, the watch says why; the loop then holds the
arm and ends the session as "robot lost". Plain floats, not numpy: a dozen numpy calls on
seven numbers cost the loop more than all its other work of a tick.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

# [s] how far behind the model a following arm may be: rosbridge's command queue holds up
# to 0.1 s of commands, a joint state may wait a tick or two on its way back, and a position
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
        """q0: the measured start [rad]; speed_ratio: the robot's (its position mode's);
        track: False when nothing is sent (a dry run), so only the limits are checked."""
        self._model = np.asarray(q0, dtype=float).tolist()
        self._cmd = list(self._model)
        speed = float(speed_ratio) * np.asarray(vmax, dtype=float)
        self.bound = tolerance + latency * speed  # [rad] the band's width beyond model and command
        self._speed, self._bound = speed.tolist(), self.bound.tolist()  # [rad/s], [rad]
        self._lower = (np.asarray(lower, dtype=float) - LIMIT_MARGIN).tolist()
        self._upper = (np.asarray(upper, dtype=float) + LIMIT_MARGIN).tolist()
        self._names = tuple(names)
        self._ticks, self._track = int(ticks), track
        self._t: float | None = None
        self.off_for = 0  # ticks in a row outside the band

    def sent(self, q: np.ndarray) -> None:
        """The command that just left for the robot."""
        self._cmd = q.tolist() if isinstance(q, np.ndarray) else [float(v) for v in q]

    def _beyond(self, q: list[float]) -> str:
        j = next(i for i, (v, lo, hi) in enumerate(zip(q, self._lower, self._upper)) if not lo <= v <= hi)
        return (f"the measured {self._names[j]} = {q[j]:.3f} rad is beyond its limits "
                f"[{self._lower[j] + LIMIT_MARGIN:.3f}, {self._upper[j] - LIMIT_MARGIN:.3f}] by more than "
                f"{LIMIT_MARGIN} rad")

    def check(self, t: float, q: np.ndarray) -> str:
        """Why the state `q` measured at `t` [s] means the robot is lost, or "" if it does not."""
        qs = q.tolist() if isinstance(q, np.ndarray) else [float(v) for v in q]
        elapsed = 0.0 if self._t is None else t - self._t
        self._t = t
        model, cmd, worst, j, inside = [], self._cmd, 0.0, -1, True
        for i, (v, lo, hi, m, c, speed, b) in enumerate(zip(qs, self._lower, self._upper, self._model, cmd,
                                                            self._speed, self._bound)):
            inside = inside and lo <= v <= hi
            step = speed * elapsed
            m += max(-step, min(step, c - m))  # the model's move towards the command
            model.append(m)
            off = max(min(m, c) - b - v, v - max(m, c) - b)  # > 0: outside the band
            if off > worst:
                worst, j = off, i
        self._model = model
        if not inside:
            return self._beyond(qs)
        if not self._track:
            return ""
        if j < 0:
            self.off_for = 0
            return ""
        self.off_for += 1
        if self.off_for < self._ticks:
            return ""
        return (f"the measured {self._names[j]} is {abs(qs[j] - cmd[j]):.3f} rad from its command "
                f"for {self.off_for} ticks (an arm following it stays within {self.bound[j]:.3f} rad of "
                "its speed-limited path)")
