"""The operator in closed loop: sub-movements of the hand, corrected by watching the gripper.

The hand is a sum of minimum-jerk sub-movements (Flash & Hogan 1985; superposed as in
`afford.intent.operator.Reach`): a primary reach towards the grasp point that undershoots
(Elliott et al. 2001) and scatters with signal-dependent noise (Meyer et al. 1988; Harris &
Wolpert 1998), then corrections. After each sub-movement the operator waits for the gripper
to stop (a practised operator knows the tracking lag), watches it for `window`, and a
reaction delay later corrects the error they saw, if it is larger than their criterion. What
they see is the real gripper (the end effector after IK), with visual noise: depth along the
line of sight from stereoacuity, across it from acuity, both growing with the seen speed.
The operator is the same with and without the fixture; only what the gripper does differs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from afford.intent.operator import min_jerk
from afford.sim.experiment.params import ExperimentParams

N_DRAWS = 256  # pre-drawn looks and sub-movements per trial (a trial uses a few dozen)


class Draws:
    """Every random number of one trial, drawn in advance from (seed, trial) so that the two
    conditions of a pair use the same ones (common random numbers), stream by stream."""

    def __init__(self, seed: int, trial: int, phase: int = 0):
        # phase 0 is the pick; later phases of a trial (the carry, the lowering) get their own
        key = [int(seed), int(trial)] + ([int(phase)] if phase else [])
        streams = np.random.SeedSequence(key).spawn(4)
        self.plan, self.track, m, v = (np.random.default_rng(s) for s in streams)
        self.motor = m.normal(size=(N_DRAWS, 3))
        self.durations = m.uniform(size=N_DRAWS)
        self.look = v.normal(size=(N_DRAWS, 3))
        self.reaction = v.uniform(size=N_DRAWS)


@dataclass(frozen=True)
class Sub:
    """One sub-movement: start [s], duration [s], displacement [m], bow at its peak [m]."""

    t0: float
    T: float
    D: np.ndarray
    bow: np.ndarray | None = None


class LoopOperator:
    """The operator of one trial.

    Args:
        start: the hand's (and the gripper's) position at t = 0 [m].
        target: the grasp point [m]; axis the approach axis (its height is measured along it).
        draws: the trial's Draws; params: the experiment's numbers.
        latency: the trial's tracking latency [s] (the operator has learnt it).
        excursion: the leave-the-funnel condition: the first look withdraws the hand instead.
    """

    def __init__(self, start, target, axis, draws: Draws, params: ExperimentParams,
                 latency: float, excursion: bool = False):
        self.p, self.d = params, draws
        self.start = np.asarray(start, float)
        self.target = np.asarray(target, float)
        self.axis = np.asarray(axis, float) / np.linalg.norm(axis)
        self.wait = params.loop.knows_latency * latency
        self.excursion = excursion
        self.n_sub = self.n_look = 0
        self.corrections = 0
        self.subs: list[Sub] = []
        op, rng = params.operator, draws.plan
        u = lambda r: float(rng.uniform(*r))  # noqa: E731
        onset, T = u(op.rest), u(op.duration)
        delta = self.target - self.start
        dist = float(np.linalg.norm(delta))
        aim = self.target - u(op.undershoot) * delta
        e1 = np.cross(delta, [0.0, 0.0, 1.0])
        e1 /= max(np.linalg.norm(e1), 1e-12)
        e2 = np.cross(delta / max(dist, 1e-12), e1)
        phi = rng.uniform(0.0, 2 * np.pi)
        bow = u(op.bow) * dist * (np.cos(phi) * e1 + np.sin(phi) * e2)
        self.excursion_dir = rng.uniform(0.0, 2 * np.pi)
        self._add(onset, T, aim - self.start, bow)
        self.next_look = self._look_time(onset + T)

    # -- the hand ----------------------------------------------------------------------
    def _add(self, t0: float, T: float, D: np.ndarray, bow: np.ndarray | None = None) -> None:
        amp = float(np.linalg.norm(D))
        noise = self.p.loop.sdn * amp / T * self.d.motor[self.n_sub % N_DRAWS]
        self.n_sub += 1
        self.subs.append(Sub(t0, T, D + noise, bow))
        self.busy_until = t0 + T

    def position(self, t: float) -> np.ndarray:
        """The true hand position at time t [s] (before tracking) [m]."""
        x = self.start.copy()
        for s in self.subs:
            if t <= s.t0:
                continue
            v = float(min_jerk(np.array([(t - s.t0) / s.T]))[0])
            x += v * s.D
            if s.bow is not None:
                x += 4.0 * v * (1.0 - v) * s.bow
        return x

    # -- looking and correcting --------------------------------------------------------
    def _reaction(self) -> float:
        lo, hi = self.p.loop.reaction
        return lo + (hi - lo) * float(self.d.reaction[self.n_look % N_DRAWS])

    def _look_time(self, moved_until: float) -> float:
        """When the next look ends in action: gripper stopped, watched, then reacted to."""
        self.stimulus = moved_until + self.wait
        return self.stimulus + self.p.loop.window + self._reaction()

    def seen_error(self, p_seen: np.ndarray, speed: float) -> np.ndarray:
        """Target minus the seen gripper, with this look's visual noise [m]."""
        lp = self.p.loop
        los = p_seen - np.asarray(lp.eye, float)
        d = float(np.linalg.norm(los))
        u = los / d
        blur = lp.speed_blur * speed
        s_depth = d * d * lp.stereo / lp.ipd + blur
        s_perp = d * lp.acuity + blur
        z = self.d.look[self.n_look % N_DRAWS]
        along = float(z @ u)
        noise = s_perp * (z - along * u) + s_depth * along * u
        return self.target - p_seen + noise

    def think(self, t: float, seen: Callable[[float, float], tuple[np.ndarray, float]]) -> None:
        """Called every tick; at a look's time, decide and maybe start a sub-movement.

        Args:
            seen: (t_from, t_to) -> (mean gripper position [m], its speed [m/s]) over that span.
        """
        if t + 1e-9 < self.next_look:
            return
        p_seen, speed = seen(self.stimulus, self.stimulus + self.p.loop.window)
        e = self.seen_error(p_seen, speed)
        self.n_look += 1
        lp, task = self.p.loop, self.p.task
        if self.excursion:
            self.excursion = False
            lat, up = lp.excursion
            D = np.array([lat * np.cos(self.excursion_dir), lat * np.sin(self.excursion_dir), 0.0])
            D = D + up * self.axis
            self._add(t, self._duration(lp.excursion_duration), D)
            self.next_look = self._look_time(self.busy_until)
            return
        h = float(e @ self.axis)
        lat = float(np.linalg.norm(e - h * self.axis))
        if lat > lp.criterion * task.lateral_tol or abs(h) > lp.criterion * task.height_tol:
            amp = float(np.linalg.norm(e))
            # a large correction is a new reach, with a reach's duration
            T = self._duration(lp.correction_duration if amp < 0.05 else self.p.operator.duration)
            self._add(t, T, lp.gain * e)
            self.corrections += 1
            self.next_look = self._look_time(self.busy_until)
        else:  # keep watching: the next look starts now
            self.next_look = self._look_time(t - self.wait)

    def _duration(self, r) -> float:
        return r[0] + (r[1] - r[0]) * float(self.d.durations[self.n_sub % N_DRAWS])
