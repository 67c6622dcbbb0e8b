"""The picking protocol: the same operator, trial by trial, in each condition.

Conditions (closed_loop.Condition): `fixture` and `no_fixture` (the paper's comparison);
`wrong_goal` (the fixture on, and the first intention turned towards the wrong object, the
other ACTION target); `leave_fixture` / `leave_no_fixture` (after the primary reach the
operator withdraws sideways past the funnel's radius and up, then comes back). Trial i uses
the draws of (seed, i) in every condition: the pairs differ only in the supervisor.
Optionally a sweep of the tracking noise (the figure the benefit depends on most).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any, Callable

import numpy as np

from afford.sim.experiment.closed_loop import Condition, TrialResult, WrongFirst, run_trial
from afford.sim.experiment.params import ExperimentParams
from afford.spec.supervisor_spec import SupervisorSpec

MAIN = (Condition("fixture", True), Condition("no_fixture", False))
TASK_TARGET = "lid"  # the paper's task: pick the lid


def extra_conditions(wrong: str | None, classifiers=("paper", "default")) -> tuple[Condition, ...]:
    """The wrong-goal and leave conditions, and the fixture switched on by each classifier."""
    out: tuple[Condition, ...] = (Condition("wrong_goal", True, wrong_goal=wrong),) if wrong else ()
    out += (Condition("leave_fixture", True, excursion=True),
            Condition("leave_no_fixture", False, excursion=True))
    return out + tuple(Condition(f"classifier_{k}", True, intent=k) for k in classifiers)


def task_geometry(spec: SupervisorSpec, target: str = TASK_TARGET):
    """The grasp point and axis of ACTION(target), and the other ACTION targets."""
    point = axis = None
    others = []
    for s in spec.states:
        if s.kind != "action" or s.target is None or s.constraint is None:
            continue
        if s.target == target:
            point = np.array(s.constraint["point"], float)
            axis = np.array(s.constraint.get("axis", [0, 0, 1]), float)
        else:
            others.append(s.target)
    if point is None:
        raise ValueError(f"the scene has no ACTION({target}) state")
    return point, axis, sorted(others)


def supervisor_for(spec: SupervisorSpec, cond: Condition, ik=None, models=None):
    """The condition's supervisor; `models` maps a condition's `intent` to an IntentModel."""
    from afford.runtime import Supervisor

    intent = None
    if cond.intent is not None:
        from afford.intent.classifier_source import ClassifierIntent

        intent = ClassifierIntent((models or {})[cond.intent])
    sup = Supervisor(spec, ik=ik, intent=intent, fixtures=cond.fixtures)
    if cond.wrong_goal:
        sup.intent_source = WrongFirst(sup.intent_source, cond.wrong_goal)
    return sup


def run_conditions(spec: SupervisorSpec, conditions, trials: int, seed: int,
                   params: ExperimentParams = ExperimentParams(),
                   tick: Callable[[], None] | None = None, models=None) -> dict[str, list[TrialResult]]:
    """Every condition's trials, in condition order; `tick` after each trial (progress)."""
    point, axis, _ = task_geometry(spec)
    from afford.ik import ArmIK
    from afford.ik.spec_arm import arm_model_of

    ik = ArmIK(robot=arm_model_of(spec))  # one IK for all: the supervisor resets q
    out = {}
    for cond in conditions:
        sup = supervisor_for(spec, cond, ik, models)
        res = []
        for i in range(trials):
            res.append(run_trial(sup, cond, seed, i, point, axis, params))
            if tick:
                tick()
        out[cond.name] = res
    return out


SWEEP_SIGMA = (0.003, 0.0065, 0.010)  # [m] tracking noise fixed at the range's ends and middle


def noise_sweep(spec: SupervisorSpec, trials: int, seed: int, params: ExperimentParams = ExperimentParams(),
                tick=None) -> list[dict]:
    """Mean task time and success with and without the fixture at fixed tracking noise."""
    rows = []
    for sigma in SWEEP_SIGMA:
        p = replace(params, operator=replace(params.operator, sigma=(sigma, sigma)))
        res = run_conditions(spec, MAIN, trials, seed, p, tick)
        row: dict[str, Any] = {"sigma_m": sigma}
        for name, rs in res.items():
            row[name] = {"mean_time_s": float(np.mean([r.time for r in rs])),
                         "median_time_s": float(np.median([r.time for r in rs])),
                         "success_rate": float(np.mean([r.success for r in rs]))}
        rows.append(row)
    return rows
