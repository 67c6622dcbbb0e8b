"""Where intentions come from: the IntentSource protocol and the geometric default.

The supervisor calls `update` once per tick, whatever the state, so a source can keep a
continuous history; `allowed` is empty when the state takes no intention. `position` is the
operator's reference (the commanded end-effector position x̄_R = x_H, base frame [m]): it is
what the operator does, it is what the datasets of `afford intent` hold, and it does not lag
or bend with the robot's constrained motion.
"""

from __future__ import annotations

import math
from typing import Callable, Mapping, Protocol, runtime_checkable

import numpy as np

from afford.constraints import Constraint, Funnel


@runtime_checkable
class IntentSource(Protocol):
    def reset(self) -> None: ...

    def update(self, t: float, position: np.ndarray, objects: Mapping[str, np.ndarray],
               allowed: frozenset[str]) -> str | None: ...


class GeometricIntent:
    """The default source until a classifier is plugged in: "inside X's funnel, heading in".

    A target is intended when the reference is inside the fixture the intention would switch
    on (a funnel: inside it; a region: within the region's leave margin) and moves towards its
    goal: for a funnel, down its axis faster than `min_speed`; for a region, towards its centre.
    Among several, the one whose goal is nearest wins.

    Args:
        candidates: called each tick, gives target node -> the constraint that intending it
            would switch on (the supervisor provides this). Without it, or for a target it
            lacks, a default funnel (radius 0.10 m, depth 0.40 m, axis up) at the object's
            position is used.
        min_speed: speed towards the goal that counts as heading in [m/s].
        smoothing: time constant of the velocity estimate's low-pass filter [s].
    """

    def __init__(self, candidates: Callable[[], Mapping[str, Constraint]] | None = None,
                 min_speed: float = 0.02, smoothing: float = 0.05):
        self.candidates = candidates
        self.min_speed = min_speed
        self.smoothing = smoothing
        self.reset()

    def reset(self) -> None:
        self._t: float | None = None
        self._x: np.ndarray | None = None
        self._v = np.zeros(3)

    def velocity(self) -> np.ndarray:
        """The filtered velocity estimate [m/s]."""
        return self._v

    def _track(self, t: float, x: np.ndarray) -> None:
        if self._t is not None and t > self._t:
            dt = t - self._t
            k = dt / (self.smoothing + dt)
            self._v = self._v + k * ((x - self._x) / dt - self._v)
        self._t, self._x = t, np.array(x, dtype=float)

    def update(self, t, position, objects, allowed):
        x = np.asarray(position, dtype=float)
        self._track(t, x)
        if not allowed:
            return None
        cands = self.candidates() if self.candidates is not None else {}
        best, best_d = None, math.inf
        for target in sorted(allowed):  # sorted: the same answer whatever the set's order
            c = cands.get(target)
            if c is None:
                if target not in objects:
                    continue
                c = Funnel.from_axis(objects[target], (0.0, 0.0, 1.0))
            if not self._heading_in(c, x):
                continue
            d = float(np.linalg.norm(x - c.goal))
            if d < best_d:
                best, best_d = target, d
        return best

    def _heading_in(self, c: Constraint, x: np.ndarray) -> bool:
        if isinstance(c, Funnel):
            return c.inside(x) and float(self._v @ c.axis) < -self.min_speed
        if c.left(x):
            return False
        to_goal = c.goal - x
        n = float(np.linalg.norm(to_goal))
        return n < 1e-9 or float(self._v @ to_goal) / n > self.min_speed
