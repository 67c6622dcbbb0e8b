"""`Supervisor`: one tick in (time, hand, gripper, poses, intention), state + command out.

Per tick: the intention source sees the operator's reference; the event rules
(afford.runtime.events) and the intention give at most one event, which the transitions
Machine applies only when the current state allows it (refused events are counted); the
state's fixture constrains the reference; the IK turns it into the next joint command,
which is checked (finite, within position and speed limits) before it leaves; an object
let go of is put down where the gripper is after that command. A bad sample (non-finite,
wrong shape, out of range) holds the last safe command and changes nothing else.
"""

from __future__ import annotations

from collections import deque
from os import PathLike
from time import perf_counter_ns
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Mapping

import numpy as np
from transitions import Machine, MachineError

from afford.command_limits import CommandLimits
from afford.constraints import Constraint
from afford.errors import InputError
from afford.runtime.diagnosed_events import UnofferedWish, grasp_nothing
from afford.runtime.events import CLOSED, Event, EventDetector, Tolerances
from afford.runtime.geometric_intent import GeometricIntent, IntentSource
from afford.runtime.load import load_spec
from afford.runtime.placed_fixtures import PlacedFixtures, approach_axis
from afford.runtime.result import StepResult
from afford.runtime.sample_check import (
    BAD_SAMPLE,
    checked_intent,
    checked_period,
    checked_q0,
    checked_sample,
    checked_time,
)
from afford.runtime.snapshot import Snapshot
from afford.runtime.target_offer import TargetOffer
from afford.runtime.world_state import ObjectStates
from afford.spec.machine import build_machine
from afford.spec.robot_spec import checked_arm
from afford.spec.supervisor_spec import SupervisorSpec, parse_spec

if TYPE_CHECKING:  # afford.ik imports pinocchio: only when the default ArmIK is built
    from afford.ik.backend import IKBackend
    from afford.runtime.why_not import Wait

__all__ = ["EXPLANATIONS_KEPT", "STAGES", "Supervisor"]

STAGES = ("intent", "fsm", "constraint", "ik")
EXPLANATIONS_KEPT = 1000


class _Model:
    """The Machine's model: transitions keeps the current state in `state`."""

    state: str

    if TYPE_CHECKING:  # added by transitions' Machine (it skips a name the class defines)
        def trigger(self, name: str, **kwargs: Any) -> bool: ...


class Supervisor:
    """The run-time supervisor of one arm.

    Args:
        spec: the compiled supervisor dict (docs/artefacts.md), a SupervisorSpec, a Scene or
            a path (see `afford.runtime.load.load_spec`).
        arm: the other arm of a two-armed robot ("left" or "right"); default the spec's arm.
        ik: an `afford.ik.backend.IKBackend`; default an `afford.ik.ArmIK` on the spec's robot.
        intent: an IntentSource; default `GeometricIntent` on this supervisor's candidates.
        fixtures: False runs the state machine but passes the operator's reference through.
        dt: control period [s] (100 Hz: the paper's joint position mode).
        law: the funnel law, "paper" (default) or "rim".
        tolerances: thresholds of the event rules.
        use_rows: also give the state's fixture to the QP as linear rows.
        q0: initial joint positions (n,) [rad or m]; default the IK's neutral pose.
        profile: record each stage's duration [ns] of the last tick in `timing`.
        put_down: a released object is put down where the gripper let it go (its pose
            moves there, with every fixture on it); False leaves poses to the caller.
    """

    def __init__(self, spec: Any, arm: str | None = None, ik: IKBackend | None = None,
                 intent: IntentSource | None = None, fixtures: bool = True, dt: float = 0.01,
                 law: str = "paper", tolerances: Tolerances = Tolerances(),
                 use_rows: bool = False, q0: np.ndarray | None = None, profile: bool = False,
                 put_down: bool = True):
        raw = load_spec(spec)
        where = str(spec) if isinstance(spec, (str, PathLike)) else None
        self.spec: SupervisorSpec = parse_spec(raw, where)  # checked before the machine is built from the same data
        self.arm: str = self.spec.arm if arm is None else checked_arm(self.spec.robot, arm, self.spec.robot_model)
        if ik is None:
            from afford.ik import ArmIK
            from afford.ik.spec_arm import arm_model_of

            ik = ArmIK(robot=arm_model_of(self.spec, self.arm))
        self.ik: IKBackend = ik
        self.fixtures: bool = fixtures
        self.dt: float = checked_period(dt)
        self.use_rows: bool = use_rows
        self.profile: bool = profile
        self.put_down: bool = put_down
        self.timing: dict[str, int] = dict.fromkeys(STAGES, 0)
        self._fixtures_placed: PlacedFixtures = PlacedFixtures(self.spec, law)
        self._wish: UnofferedWish = UnofferedWish()
        self.world: ObjectStates = ObjectStates(self.spec)
        self._offer: TargetOffer = TargetOffer(self.spec.intents, self.world, self._effective)
        self.intent_source: IntentSource = intent if intent is not None else GeometricIntent(self.candidates)
        self.detector: EventDetector = EventDetector(tolerances)
        self.model: _Model = _Model()
        self.machine: Machine = build_machine(raw, self.model)
        self._q0: np.ndarray = checked_q0(ik.q_neutral if q0 is None else q0, len(ik.lower))
        self._limits: CommandLimits = CommandLimits(ik.lower, ik.upper, ik.vmax, self.dt)
        self.reset()

    @classmethod
    def from_scene(cls, path_or_scene: Any, **kwargs: Any) -> Supervisor:
        """A supervisor compiled from a scene (file or Scene) or read from compiled artefacts."""
        return cls(load_spec(path_or_scene), **kwargs)

    # -- state ---------------------------------------------------------------------------

    def reset(self) -> None:
        """Back to the initial state, nominal poses, q0; counters cleared."""
        self.machine.set_state(self.spec.initial, self.model)
        self.world.reset()
        self._offer.reset()
        # the latest refused or diagnosed events, with their reasons (bounded: a live loop runs for hours)
        self.explanations: deque[Event] = deque(maxlen=EXPLANATIONS_KEPT)
        self._fixtures_placed.reset()
        self._positions = self._fixtures_placed.positions
        self.objects = MappingProxyType(self._positions)
        self.held_offset = np.zeros(3)
        self._let_go: tuple[str, np.ndarray] | None = None  # (object, offset) released this tick
        self.q = _read_only(self._q0.copy())
        self.ee = _read_only(np.array(self.ik.fk(self.q)[0], dtype=float))
        self._ref = self._cref = self.ee
        self._was_closed = False
        self._intent: str | None = None
        self._wish.reset()
        self.refused = 0
        self.holds = 0
        self.entered: list[tuple[float, str]] = [(0.0, self.spec.initial)]
        self.intent_source.reset()
        self._enter(self.ee)

    @property
    def state(self) -> str:
        return self.model.state

    @property
    def object_states(self) -> Mapping[str, str]:
        """Stateful object -> its current state (read-only view)."""
        return self.world.view

    def allowed(self) -> frozenset[str]:
        """Target nodes an intention may name now: the state's, whose objects are in their state."""
        return self._offer.allowed(self.state)

    @property
    def spent(self) -> tuple[str, Constraint] | None:
        """The node just let go of or pressed and its fixture: not offered until the hand leaves it."""
        return self._offer.spent_fixture(self.state)

    def candidates(self) -> Mapping[str, Constraint]:
        """Target node -> the fixture that intending it would switch on, from this state."""
        return self._offer.candidates(self.state)

    def observe_states(self, states: Mapping[str, Any], t: float = 0.0) -> tuple[Event, ...]:
        """Observed object states (object -> state), e.g. from object recognition.

        When the current ACTION or INTERACTION acts on a node that is no longer current (the
        lock was seen open during the unlocking), it ends as if left: `leave` or `done`
        (reason "... now"), without an effect. Returns that event, if any.
        """
        events = self._observe_states(states, t)
        self._put_down()
        return events

    def _observe_states(self, states: Mapping[str, Any], t: float) -> tuple[Event, ...]:
        if not self.world.observe(states, t):
            return ()
        self._offer.changed()
        info = self.spec.by_name[self.state]
        why = self.world.why_not(info.target) if info.target is not None else None
        if why is None or info.kind not in ("action", "interaction"):
            return ()
        trigger = "leave" if info.kind == "action" else "done"
        return (self._fire(Event(trigger, info.target, f"{why} now"), t),)

    def snapshot(self) -> Snapshot:
        """What the last tick left (state, reference, end effector, gripper, intent, fixture)."""
        return Snapshot(self.state, self._ref, self.ee, self._was_closed, self._intent, self._current)

    def explain(self) -> list[Wait]:
        """Each transition that could leave the current state and what it waits for
        (afford.runtime.why_not.Wait items; docs/runtime.md "Why nothing happens")."""
        from afford.runtime.why_not import explain

        return explain(self)

    @property
    def constraint(self) -> Constraint | None:
        """The current state's fixture as applied (re-placed, shifted to the held point)."""
        return self._current

    def _effective(self, name: str) -> Constraint | None:
        c = self._fixtures_placed.get(name)
        if c is not None and self.spec.by_name[name].kind == "interaction":
            # The controlled point is the held object's frame origin: the fixture acts on
            # (gripper - held_offset), i.e. it is translated by held_offset for the gripper.
            c = c.shifted(self.held_offset)
        return c

    def _enter(self, ref: np.ndarray) -> None:
        self._current = self._effective(self.state)
        self._axis = approach_axis(self._current)
        self.detector.enter(self._current, ref)
        self._offer.changed()

    def update_poses(self, poses: Mapping[str, Any]) -> None:
        """Observed object poses (node id -> position (3,) or 4x4) replace the current ones.

        All or nothing: every pose is checked and every fixture on it re-placed before any
        is applied. Raises InputError (nothing changed) on an unknown node or a bad pose.
        """
        self._fixtures_placed.update(poses)
        self._current = self._effective(self.state)
        self._axis = approach_axis(self._current)
        self._offer.changed()

    # -- the tick ------------------------------------------------------------------------

    def step(self, t: float, hand: Any, gripper: float, poses: Mapping[str, Any] | None = None,
             intent: str | None = None, states: Mapping[str, str] | None = None) -> StepResult:
        """One control tick.

        Args:
            t: time [s].
            hand: the operator's reference x̄_R (3,) [m, base].
            gripper: 0 open .. 1 closed.
            poses: observed object poses, node id -> position (3,) or 4x4 (base <- object).
            intent: an intended target node that overrides the intention source.
            states: observed object states, stateful object -> state name (`{"lock": "open"}`).

        Returns:
            The StepResult; on a bad sample (a time, hand, gripper or intent that is not
            a finite number of plausible size, see afford.runtime.sample_check), the last
            command held (`hold=True`) and nothing else changed.

        Raises:
            InputError: bad `poses` (unknown node, not a pose); nothing of them is applied.
        """
        t0 = perf_counter_ns()
        if poses:  # object poses are a separate sensor: they apply even in a hand-tracking gap
            self.update_poses(poses)
        now = checked_time(t)
        # observed states are a separate sensor, like poses: they apply in a hand-tracking gap
        seen = self._observe_states(states, now) if states and now is not None else ()
        sample = checked_sample(hand, gripper)  # the same test and words as the recording readers
        if isinstance(sample, str) or now is None or not checked_intent(intent):
            return self._hold(Event("gap", reason=sample if isinstance(sample, str) else BAD_SAMPLE))
        t = now
        x, g = sample
        closed = g >= CLOSED
        self._offer.forget_spent(self.state, x)
        allowed = self.allowed()
        predicted = self.intent_source.update(t, x, self._offer.goals(self.state, self.objects), allowed)
        want = intent if intent is not None else predicted
        t1 = perf_counter_ns()
        events = self._events(t, x, closed, want, allowed)
        if intent is None and not events:
            events = self._unoffered_wish(allowed)
        self._was_closed = closed
        t2 = perf_counter_ns()
        c = self._current
        cref = c.apply(x) if (self.fixtures and c is not None) else x
        t3 = perf_counter_ns()
        rows = c.rows(cref) if (self.use_rows and self.fixtures and c is not None) else None
        axis = self._axis if self.fixtures else None
        q = self.ik.step(self.q, cref, R_target=None, dt=self.dt, rows=rows, axis=axis)
        if not self._safe(q):
            self.holds += 1
            events = events + (Event("hold", reason="unsafe IK output"),)
            q = self.q
        else:
            self.q = _read_only(np.array(q, dtype=float))
        self.ee = _read_only(np.array(self.ik.fk(self.q)[0], dtype=float))
        self._put_down()
        t4 = perf_counter_ns()
        if self.profile:
            self.timing = {"intent": t1 - t0, "fsm": t2 - t1, "constraint": t3 - t2, "ik": t4 - t3}
        self._ref, self._cref, self._intent = x, cref, want
        # q, ee and x are read-only and replaced, never changed, from tick to tick: shared, not copied
        return StepResult(self.state, x, cref, self.q, self.ee, want, seen + events)

    def _events(self, t: float, x: np.ndarray, closed: bool, want: str | None,
                allowed: frozenset[str]) -> tuple[Event, ...]:
        info = self.spec.by_name[self.state]
        kind = "contact" if info.contact else info.kind
        ev = self.detector.detect(kind, self._current, x, self.ee, closed, self._was_closed, t)
        if ev is not None and not ev.applied:  # a diagnosis (a grasp outside the capture zone)
            self.explanations.append(ev)
            return (ev,)
        if ev is None and closed and not self._was_closed and kind == "free_motion":
            return self._grasp_nothing()
        if ev is None and want is not None:
            if want in allowed:
                ev = Event("intend", want)
            elif want != info.target:
                self.refused += 1
                why = self.world.why_not(want) if want in self._offer.targets[self.state] else None
                refused = Event("intend", want, why or "not allowed in " + self.state, applied=False)
                self.explanations.append(refused)
                return (refused,)
        if ev is None:
            return ()
        return (self._fire(ev, t, x),)

    def _unoffered_wish(self, allowed: frozenset[str]) -> tuple[Event, ...]:
        """A classifier sure of a target this state does not offer (afford.runtime.diagnosed_events)."""
        state = self.state
        offered = self._offer.targets[state]

        def why_not(node: str) -> str | None:
            return self.world.why_not(node) if node in offered else None

        ev = self._wish.check(self.intent_source, allowed, state, self.spec.by_name[state].target, why_not)
        if ev is None:
            return ()
        self.explanations.append(ev)
        return (ev,)

    def _grasp_nothing(self) -> tuple[Event, ...]:
        """The gripper closed in FREE_MOTION: nothing is intended, so nothing can be grasped."""
        points: dict[str, Constraint] = {}
        for target in self.allowed():
            dest = self.spec.intents[self.state][target]
            c = self._effective(dest)
            if c is not None and not self.spec.by_name[dest].contact:
                points[target] = c
        ev = grasp_nothing(self.state, self.ee, points)
        self.explanations.append(ev)
        return (ev,)

    def fire(self, ev: Event, t: float, ref: np.ndarray | None = None) -> Event:
        """Offer an event to the machine; apply it if the state allows it, else count it.

        An object let go of (the state left held it, the new one holds nothing) is put down
        where the gripper is (`put_down`); inside `step`, where the gripper is after the
        tick's command.
        """
        out = self._fire(ev, t, ref)
        self._put_down()
        return out

    def _fire(self, ev: Event, t: float, ref: np.ndarray | None = None) -> Event:
        before = self.state
        try:
            ok = self.model.trigger(ev.trigger, target=ev.target)
        except (MachineError, AttributeError):  # AttributeError: a trigger this machine has nowhere
            ok = False
        if not ok:
            self.refused += 1
            refused = Event(ev.trigger, ev.target, ev.reason or "not allowed in " + before, False)
            self.explanations.append(refused)
            return refused
        left = self.spec.by_name[before]
        if ev.trigger == "release" or (ev.trigger == "done" and left.contact):
            # not offered again until the hand has left it: no press loop, no re-grasp on letting go
            self._offer.spent = left.object if ev.trigger == "release" else left.target
        if ev.trigger == "done" and ev.reason == "complete" and left.effect is not None:
            obj, state = left.effect
            if self.world.set(obj, state, t, f"{left.label} done"):
                self._offer.changed()
        info = self.spec.by_name[self.state]
        if left.object is not None and left.object in self._positions and info.object is None:
            self._let_go = (left.object, self.held_offset)  # put down at the end of the tick
        if ev.trigger == "grasp" and info.object in self._positions:
            self.held_offset = self.ee - self._positions[info.object]
        elif ev.trigger == "release":
            self.held_offset = np.zeros(3)
        self.entered.append((float(t), self.state))
        self._enter(self._ref if ref is None else ref)
        return ev

    def _put_down(self) -> None:
        """The object let go of since the last call lies where the gripper now is (minus its offset)."""
        if self._let_go is None:
            return
        obj, offset = self._let_go
        self._let_go = None
        if self.put_down:
            try:
                self.update_poses({obj: self.ee - offset})
            except InputError:  # a place the pose check refuses (beyond its bound): it stays where it was
                pass

    def _safe(self, q: Any) -> bool:
        """Finite, within position and speed limits (afford.command_limits)."""
        return self._limits.accepts(q, self.q)

    def _hold(self, ev: Event) -> StepResult:
        self.holds += 1
        self._put_down()
        return StepResult(self.state, self._ref, self._cref.copy(), self.q, self.ee, None, (ev,), hold=True)


def _read_only(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a
