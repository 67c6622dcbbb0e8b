"""One trial in closed loop: operator -> tracker -> supervisor (fixtures or not) -> IK -> seen.

Each tick (100 Hz): the operator may start a correction from what they saw; the tracker
gives the reference (their hand as a Kinect sees it); the supervisor steps (intention,
events, the fixture when on, IK); the success rule watches the gripper. When it is met the
operator closes the gripper (the next tick sends it, so the supervisor sees its `grasp`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from afford.sim.experiment.operator_loop import Draws, LoopOperator
from afford.sim.experiment.params import ExperimentParams
from afford.sim.experiment.success import DwellMonitor, errors
from afford.sim.experiment.tracker import Tracker

TRACE_EVERY = 2  # keep every 2nd tick (50 Hz) of the distance for the figures
GRASP_TICKS = 20  # ticks the closed gripper is sent for, until the supervisor takes the grasp


@dataclass(frozen=True)
class Condition:
    """What differs between conditions: the fixture, a wrong first intention, an excursion,
    and the intention source (None: the run time's geometric default; else the name of a
    classifier the protocol is given, run through afford.intent's trigger)."""

    name: str
    fixtures: bool
    wrong_goal: str | None = None
    excursion: bool = False
    intent: str | None = None


@dataclass(frozen=True, eq=False)
class TrialResult:
    """What one trial did.

    Attributes:
        success: the rule was met before the time limit; time the close instant [s]
            (the time limit on a failure).
        lateral, height: the gripper's lateral and height error at the close (or the limit) [m].
        exits: funnel exits (applied `leave` events); corrections the operator's corrective
            sub-movements; grasped whether the supervisor applied its `grasp` at the close.
        entered: (time [s], state) of the states entered.
        t, dist: the trace of |gripper − grasp point| over time for the figures [s], [m].
    """

    condition: str
    trial: int
    success: bool
    time: float
    lateral: float
    height: float
    exits: int
    corrections: int
    grasped: bool
    entered: tuple
    t: np.ndarray = field(repr=False)
    dist: np.ndarray = field(repr=False)


class WrongFirst:
    """An IntentSource that turns the first intention of `inner` into `wrong`, once."""

    def __init__(self, inner, wrong: str):
        self.inner, self.wrong = inner, wrong
        self.reset()

    def reset(self) -> None:
        self.inner.reset()
        self.fired = False

    def update(self, t, position, objects, allowed):
        got = self.inner.update(t, position, objects, allowed)
        if got is not None and not self.fired and self.wrong in allowed:
            self.fired = True
            return self.wrong
        return got


def seen_over(ee: np.ndarray, k: int, dt: float, a: float, b: float, shift: float = 0.0) -> tuple[np.ndarray, float]:
    """What the operator saw of the gripper from time a to b [s] (plus `shift`), up to tick k of
    `ee` (positions per tick [m]): its mean position [m] and its speed [m/s]."""
    i = max(0, min(int(round((a + shift) / dt)), k))
    j = max(i + 1, min(int(round((b + shift) / dt)) + 1, k + 1))
    seg = ee[i:j]
    if len(seg) < 2:
        return seg.mean(axis=0), 0.0
    h = len(seg) // 2  # speed: the two halves' means, h ticks apart
    return seg.mean(axis=0), float(np.linalg.norm(seg[h:].mean(axis=0) - seg[:h].mean(axis=0))) / (h * dt)


def run_trial(sup, cond: Condition, seed: int, trial: int, target, axis,
              params: ExperimentParams = ExperimentParams()) -> TrialResult:
    """Run one trial on a supervisor (built for this condition; it is reset here)."""
    sup.reset()
    dt, task = params.dt, params.task
    draws = Draws(seed, trial)
    n = int(round(task.time_limit / dt)) + 1
    tracker = Tracker(draws.track, params.operator, task.time_limit + 1.0, params.max_gap)
    op = LoopOperator(sup.ee.copy(), target, axis, draws, params, tracker.latency, cond.excursion)
    monitor = DwellMonitor(target, axis, task)
    ee = np.zeros((n + 1, 3))  # the gripper at each tick, for what the operator sees
    ee[0] = sup.ee

    exits, closed_at, grasped, k, last = 0, None, False, 0, 0
    for k in range(1, n + GRASP_TICKS):
        t = k * dt
        op.think(t, functools.partial(seen_over, ee, k, dt))
        ref = tracker.reference(t, op.position)
        r = sup.step(t, ref, 1.0 if closed_at is not None else 0.0)
        ee[min(k, n)] = r.ee
        for e in r.events:
            if e.applied and e.trigger == "leave":
                exits += 1
            if e.applied and e.trigger == "grasp":
                grasped = True
        if closed_at is None:
            last = k
            if monitor.update(t, r.ee):
                closed_at = t
            elif k >= n - 1:
                break
        elif grasped or k - last >= GRASP_TICKS:  # a gap tick holds the gripper too: retry
            break
    lat, h = errors(ee[last], target, axis)
    times = np.arange(0, last + 1, TRACE_EVERY) * dt
    dist = np.linalg.norm(ee[0:last + 1:TRACE_EVERY] - np.asarray(target, float), axis=1)
    return TrialResult(cond.name, trial, closed_at is not None,
                       closed_at if closed_at is not None else task.time_limit,
                       float(lat[0]), float(h[0]), exits, op.corrections, grasped,
                       tuple(sup.entered), times, dist)
