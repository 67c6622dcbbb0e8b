"""Where intentions come from: the IntentSource protocol and the geometric default.

The supervisor calls `update` once per tick, whatever the state, so a source can keep a
continuous history; `allowed` is empty when the state takes no intention. `position` is the
operator's reference (the commanded end-effector position x̄_R = x_H, base frame [m]): it is
what the operator does, it is what the datasets of `afford intent` hold, and it does not lag
or bend with the robot's constrained motion.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Mapping, Protocol, runtime_checkable

import numpy as np

from afford.constraints import Constraint, Funnel

AT_GOAL = 1e-9  # [m] a reference this close to a region's goal counts as heading in


@runtime_checkable
class IntentSource(Protocol):
    def reset(self) -> None: ...

    def update(self, t: float, position: np.ndarray, objects: Mapping[str, np.ndarray],
               allowed: frozenset[str]) -> str | None: ...


MAX_SPEED = 5.0  # [m/s] per axis: faster than any hand (reaches peak near 1-2 m/s)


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
        smoothing: time constant of the velocity estimate's low-pass filter [s]. Each
            sample's finite-difference velocity is clipped to ±MAX_SPEED per axis first, so
            one tracking jump (metres in a tick) unsettles the estimate for a few ticks,
            not for seconds.
    """

    def __init__(self, candidates: Callable[[], Mapping[str, Constraint]] | None = None,
                 min_speed: float = 0.05, smoothing: float = 0.1):
        self.candidates = candidates
        self.min_speed = min_speed
        self.smoothing = smoothing
        self.reset()

    def reset(self) -> None:
        self._t: float | None = None
        self._x = (0.0, 0.0, 0.0)
        self._v = [0.0, 0.0, 0.0]

    def velocity(self) -> np.ndarray:
        """The filtered velocity estimate [m/s]."""
        return np.array(self._v)

    def _track(self, t: float, position: Any) -> None:
        # plain floats: this runs every tick, and small numpy arrays cost µs per operation
        x = (float(position[0]), float(position[1]), float(position[2]))
        if self._t is not None and t > self._t:
            dt = t - self._t
            k = dt / (self.smoothing + dt)
            v, p = self._v, self._x
            for i in range(3):
                # a tracking jump is not a hand speed: clipped, it cannot swamp the filter
                d = min(max((x[i] - p[i]) / dt, -MAX_SPEED), MAX_SPEED)
                v[i] += k * (d - v[i])
        self._t, self._x = t, x

    def update(self, t: float, position: np.ndarray, objects: Mapping[str, np.ndarray],
               allowed: frozenset[str]) -> str | None:
        self._track(t, position)
        if not allowed:
            return None
        x = np.asarray(position, dtype=float)
        cands = self.candidates() if self.candidates is not None else {}
        best, best_d = None, math.inf
        for target in sorted(allowed):  # sorted: the same answer whatever the set's order
            c: Constraint | None = cands.get(target)
            if c is None:
                if target not in objects:
                    continue
                c = Funnel.from_axis(objects[target], (0.0, 0.0, 1.0))
            if not self._heading_in(c, x):
                continue
            g = c.goal
            d = math.dist((x[0], x[1], x[2]), (g[0], g[1], g[2]))
            if d < best_d:
                best, best_d = target, d
        return best

    def explain(self, target: str, c: Constraint | None) -> str:
        """What intending `target` waits for, from the last tick (Supervisor.explain)."""
        if c is None:
            return f"no fixture for {target} from here"
        x = np.asarray(self._x, dtype=float)
        d = float(np.linalg.norm(x - c.goal))
        if isinstance(c, Funnel):
            if not c.inside(x):
                return (f"the reference entering the approach funnel of {target} (radius {c.radius * 100:.1f} cm, "
                        f"depth {c.depth * 100:.1f} cm); it is outside, {d * 100:.1f} cm from the goal")
            v = -float(self.velocity() @ c.axis)
            return (f"the reference moving down the funnel of {target} faster than {self.min_speed:.2f} m/s; "
                    f"it is inside, {d * 100:.1f} cm from the goal, moving in at {v:.2f} m/s")
        if c.left(x):
            return f"the reference reaching the region of {target}; it is {d * 100:.1f} cm from its centre"
        return (f"the reference moving towards the centre of {target}'s region faster than "
                f"{self.min_speed:.2f} m/s; it is {d * 100:.1f} cm from it")

    def _heading_in(self, c: Constraint, x: np.ndarray) -> bool:
        v = self._v
        if isinstance(c, Funnel):
            a = c.axis
            return v[0] * a[0] + v[1] * a[1] + v[2] * a[2] < -self.min_speed and c.inside(x)
        if c.left(x):
            return False
        d = c.goal - x
        n = math.sqrt(float(d @ d))
        return n < AT_GOAL or (v[0] * d[0] + v[1] * d[1] + v[2] * d[2]) / n > self.min_speed
