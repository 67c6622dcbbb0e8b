"""One trial with real grasps: pick the lid, carry it over the pot, lower it, let go.

The same closed-loop operator as the kinematic trial (closed_loop.py), now over four moves,
each a sub-movement plan of its own from where the hand is (its own draws, Draws(seed, trial,
move); the first move's are the kinematic trial's): above the lid, down to its grasp point
(close, and keep still while the fingers clamp), above the pot, down onto it (open). A move
to a point above ends when it is passed near; the others by the success rule
(success.DwellMonitor), on the gripper before the lift and on the lid after it. The arm and
the lid are simulated (afford.physics): the lid moves only if the fingers squeeze it, its
measured pose goes back to the supervisor every tick, and once it has settled after the
release that pose alone decides the trial.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, replace

import numpy as np

from afford.sim.experiment.closed_loop import Condition, seen_over
from afford.sim.experiment.operator_loop import Draws, LoopOperator
from afford.sim.experiment.params import ExperimentParams, PlaceParams
from afford.sim.experiment.success import DwellMonitor, errors
from afford.sim.experiment.tracker import Tracker
from afford.spec.supervisor_spec import SupervisorSpec


@dataclass(frozen=True)
class PlaceGeometry:
    """Where the task happens [m, base frame].

    Attributes:
        target: the object picked; grasp, grasp_axis: its grasp point and approach axis.
        place, place_axis: where its origin goes (the interaction's slot point) and the axis
            it is lowered along.
        offset: the grasp point minus the object's origin in the scene.
    """

    target: str
    grasp: np.ndarray
    grasp_axis: np.ndarray
    place: np.ndarray
    place_axis: np.ndarray
    offset: np.ndarray


@dataclass(frozen=True, eq=False)
class PlaceResult:
    """What one pick-and-place trial did.

    Attributes:
        success: the lid let go in time and, settled, on its place (upright, within the
            tolerances); time the release instant [s] (the time limit on a failure).
        picked: when the gripper was closed on the lid [s], None if never.
        grasped: the supervisor applied its `grasp`; carried: the lid was measured up after
            the carry; released: the gripper was opened over the place.
        lateral, height, tilt: the settled lid's origin from the place point, across [m] and
            along [m] the axis, and its tilt [deg].
        entered: (time [s], state) of the states entered.
    """

    condition: str
    trial: int
    success: bool
    time: float
    picked: float | None
    grasped: bool
    carried: bool
    released: bool
    lateral: float
    height: float
    tilt: float
    entered: tuple = field(default=(), repr=False)


def place_geometry(spec: SupervisorSpec, target: str) -> PlaceGeometry:
    """The grasp of ACTION(target) and the slot of the first INTERACTION(target, ...) with a funnel.

    Raises ValueError when the scene has no such states.
    """
    grasp = place = None
    for s in spec.states:
        c = s.constraint
        if c is None or c.get("type") != "funnel":
            continue
        axis = np.array(c.get("axis", [0, 0, 1]), float)
        if s.kind == "action" and s.target == target:
            grasp = (np.array(c["point"], float), axis / np.linalg.norm(axis))
        elif s.kind == "interaction" and s.object == target and place is None:
            place = (np.array(c["point"], float), axis / np.linalg.norm(axis))
    if grasp is None or place is None:
        raise ValueError(f"the scene needs ACTION({target}) and an INTERACTION({target}, ...) with an "
                         "approach funnel (where it is put)")
    origin = np.array(next(o["position"] for o in spec.objects if o["id"] == target), float)
    return PlaceGeometry(target, grasp[0], grasp[1], place[0], place[1], grasp[0] - origin)


class _Hand:
    """The operator's hand over the phases: each a LoopOperator started at (t0, where the hand was)."""

    def __init__(self) -> None:
        self.phases: list[tuple[float, LoopOperator]] = []

    def position(self, t: float) -> np.ndarray:
        for t0, op in reversed(self.phases):
            if t >= t0:
                return op.position(t - t0)
        return self.phases[0][1].position(t)


def run_place_trial(sup, world, cond: Condition, seed: int, trial: int, geo: PlaceGeometry,
                    params: ExperimentParams = ExperimentParams(),
                    place: PlaceParams = PlaceParams()) -> PlaceResult:
    """Run one trial on a supervisor and a physics world (afford.physics.feedback.MeasuredWorld)
    built for this condition; both are reset here, so trials do not depend on one another."""
    sup.reset()
    world.start(sup)
    sup.put_down = False  # the lid is where the physics measures it
    dt = params.dt
    task = replace(params.task, time_limit=place.time_limit)
    n = int(round(place.time_limit / dt)) + 1
    draws = Draws(seed, trial)
    tracker = Tracker(draws.track, params.operator, place.time_limit + 1.0, params.max_gap)
    hand = _Hand()
    # what the operator watches, per tick: the gripper on the way to the lid, then the lid
    # (as the gripper would be were the lid where it was in the hand at the lift)
    watched = np.zeros((n + 1, 3))
    watched[0] = sup.ee

    def begin(t0: float, aim: np.ndarray, axis: np.ndarray, phase: int) -> DwellMonitor:
        start = hand.position(t0) if hand.phases else sup.ee.copy()
        op = LoopOperator(start, aim, axis, Draws(seed, trial, phase), params, tracker.latency,
                          cond.excursion and phase == 0)
        hand.phases.append((t0, op))
        # a point above only has to be passed near: no dwell, looser tolerances
        rule = replace(task, lateral_tol=place.hover_tol, height_tol=place.hover_tol, dwell=0.0) if phase in (0, 2) else task
        return DwellMonitor(aim, axis, rule)

    # the moves, each ended by the dwell rule: above the lid, down to its grasp point, (close),
    # above the place, down onto it, (open); the place's aims use the offset the operator sees
    aim_offset = geo.offset
    moves = (lambda: geo.grasp + place.clearance * geo.grasp_axis, lambda: geo.grasp,
             lambda: geo.place + aim_offset + place.clearance * geo.place_axis,
             lambda: geo.place + aim_offset + place.above * geo.place_axis)
    phase, gripper, until = 0, 0.0, math.inf
    monitor = begin(0.0, moves[0](), geo.grasp_axis, 0)
    picked = released = None
    grasped = carried = False
    start_z = float(world.last.poses[geo.target][2, 3])
    for k in range(1, n):
        t = k * dt
        if until == math.inf:  # a move: the operator watches and corrects
            t0, op = hand.phases[-1]
            op.think(t - t0, functools.partial(seen_over, watched, k, dt, shift=t0))
        r = sup.step(t, tracker.reference(t, hand.position), gripper)
        world.tick(sup, r.q, gripper)
        grasped |= any(e.applied and e.trigger == "grasp" for e in r.events)
        lid = world.last.poses[geo.target]
        watched[k] = r.ee if phase < 2 else lid[:3, 3] + aim_offset
        if until == math.inf and monitor.update(t, watched[k]):
            if phase == 1:  # at the grasp point: close, and keep still while the fingers clamp
                gripper, picked, until = 1.0, t, t + place.grip
                continue
            if phase == 3:  # over the place: let go, and wait for the lid to settle
                gripper, released, until = 0.0, t, t + place.settle
                continue
            if phase == 2:
                carried = float(lid[2, 3]) - start_z > place.carried
            phase += 1
            monitor = begin(t, moves[phase](), geo.place_axis if phase >= 2 else geo.grasp_axis, phase)
        elif t >= until:
            if released is not None:
                break
            if np.linalg.norm(r.ee - lid[:3, 3] - geo.offset) < 0.05:
                aim_offset = r.ee - lid[:3, 3]  # where the operator sees the lid in the hand
            phase, until = 2, math.inf
            monitor = begin(t, moves[2](), geo.place_axis, 2)
    lateral, height, tilt = _judge(world.last.poses.get(geo.target), geo)
    ok = (released is not None and lateral <= place.lateral_tol and abs(height) <= place.height_tol
          and tilt <= place.tilt_tol)
    return PlaceResult(cond.name, trial, ok, released if released is not None and ok else place.time_limit,
                       picked, grasped, carried, released is not None, lateral, height, tilt,
                       tuple(sup.entered))


def _judge(T: np.ndarray | None, geo: PlaceGeometry) -> tuple[float, float, float]:
    """The object's origin from the place point (across, along the axis) [m] and its tilt [deg]."""
    if T is None:
        return math.inf, math.inf, 180.0
    lat, h = errors(T[:3, 3], geo.place, geo.place_axis)
    cos = float(np.clip(T[:3, 2] @ geo.place_axis, -1.0, 1.0))
    return float(lat[0]), float(h[0]), math.degrees(math.acos(cos))
