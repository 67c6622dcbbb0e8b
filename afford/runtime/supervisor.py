"""`Supervisor`: one tick in (time, hand, gripper, poses, intention), state + command out.

Per tick: the intention source sees the operator's reference; the event rules
(afford.runtime.events) and the intention give at most one event, which the transitions
Machine applies only when the current state allows it (refused events are counted); the
state's fixture constrains the reference; the IK turns it into the next joint command,
which is checked (finite, within position and speed limits) before it leaves. A bad sample
(non-finite, wrong shape) holds the last safe command and changes nothing else.
"""

from __future__ import annotations

import math
from collections import deque
from numbers import Real
from os import PathLike
from time import perf_counter_ns
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Mapping

import numpy as np
from transitions import Machine, MachineError

from afford.constraints import Constraint, Funnel, from_spec
from afford.errors import InputError
from afford.runtime.events import CLOSED, Event, EventDetector, Tolerances
from afford.runtime.geometric_intent import GeometricIntent, IntentSource
from afford.runtime.input_range import sample_problem
from afford.runtime.load import load_spec
from afford.runtime.result import StepResult
from afford.runtime.sample_check import (
    checked_gripper,
    checked_hand,
    checked_intent,
    checked_period,
    checked_poses,
    checked_q0,
    checked_time,
)
from afford.runtime.world_state import ObjectStates
from afford.spec.machine import build_machine
from afford.spec.supervisor_spec import SupervisorSpec, parse_spec

if TYPE_CHECKING:  # afford.ik imports pinocchio: only when the default ArmIK is built
    from afford.ik.backend import IKBackend
    from afford.runtime.why_not import Wait

STAGES = ("intent", "fsm", "constraint", "ik")
EXPLANATIONS_KEPT = 1000
LIMIT_TOL = 1e-9  # [rad] a command may pass a position limit, or the speed limit, by this much
SPEED_RTOL = 1e-6  # [1] relative slack on the speed limit vmax·dt (float rounding of dt)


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
        arm: "left" or "right"; default the spec's arm.
        ik: an `afford.ik.backend.IKBackend`; default `afford.ik.ArmIK(arm)`.
        intent: an IntentSource; default `GeometricIntent` on this supervisor's candidates.
        fixtures: False runs the state machine but passes the operator's reference through.
        dt: control period [s] (100 Hz: Baxter's joint position mode).
        law: the funnel law, "paper" (default) or "rim".
        tolerances: thresholds of the event rules.
        use_rows: also give the state's fixture to the QP as linear rows.
        q0: initial joint positions (7,) [rad]; default the IK's neutral pose.
        profile: record each stage's duration [ns] of the last tick in `timing`.
    """

    def __init__(self, spec: Any, arm: str | None = None, ik: IKBackend | None = None,
                 intent: IntentSource | None = None, fixtures: bool = True, dt: float = 0.01,
                 law: str = "paper", tolerances: Tolerances = Tolerances(),
                 use_rows: bool = False, q0: np.ndarray | None = None, profile: bool = False):
        raw = load_spec(spec)
        where = str(spec) if isinstance(spec, (str, PathLike)) else None
        self.spec: SupervisorSpec = parse_spec(raw, where)  # checked before the machine is built from the same data
        self.arm: str = arm or self.spec.arm
        if self.arm not in ("left", "right"):
            raise InputError(f"arm must be 'left' or 'right', not {self.arm!r}")
        if ik is None:
            from afford.ik import ArmIK

            ik = ArmIK(arm=self.arm)
        self.ik: IKBackend = ik
        self.fixtures: bool = fixtures
        self.dt: float = checked_period(dt)
        self.use_rows: bool = use_rows
        self.profile: bool = profile
        self.timing: dict[str, int] = dict.fromkeys(STAGES, 0)
        self._nominal: dict[str, np.ndarray] = {}
        for o in self.spec.objects:
            pose = np.eye(4)
            pose[:3, :3] = np.asarray(o.get("rotation", np.eye(3)), dtype=float)
            pose[:3, 3] = np.asarray(o["position"], dtype=float)
            self._nominal[str(o["id"])] = pose
        self._base: dict[str, Constraint] = {
            name: from_spec(s.constraint, law=law)
            for name, s in self.spec.by_name.items() if s.constraint is not None
        }
        self._allowed: dict[str, frozenset[str]] = {n: frozenset(v) for n, v in self.spec.intents.items()}
        self.world: ObjectStates = ObjectStates(self.spec)
        self._allowed_now: tuple[str, int, str | None, frozenset[str]] | None = None
        self.intent_source: IntentSource = intent if intent is not None else GeometricIntent(self.candidates)
        self.detector: EventDetector = EventDetector(tolerances)
        self.model: _Model = _Model()
        self.machine: Machine = build_machine(raw, self.model)
        self._q0: np.ndarray = checked_q0(ik.q_neutral if q0 is None else q0, len(ik.lower))
        eps = LIMIT_TOL
        self._limits: tuple[np.ndarray, np.ndarray, np.ndarray] = (
            np.asarray(ik.lower, dtype=float) - eps, np.asarray(ik.upper, dtype=float) + eps,
            np.asarray(ik.vmax, dtype=float) * self.dt * (1 + SPEED_RTOL) + eps)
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
        self._allowed_now = None
        self._spent: str | None = None  # the node just let go of or pressed, until the hand leaves it
        # the latest refused or diagnosed events, with their reasons (bounded: a live loop runs for hours)
        self.explanations: deque[Event] = deque(maxlen=EXPLANATIONS_KEPT)
        self._poses = {k: v.copy() for k, v in self._nominal.items()}
        self._positions = {k: v[:3, 3].copy() for k, v in self._poses.items()}
        self.objects = MappingProxyType(self._positions)
        self._placed: dict[str, Constraint] = dict(self._base)
        self.held_offset = np.zeros(3)
        self._cands: dict[str, Constraint] | None = None
        self.q = self._q0.copy()
        self.ee = np.asarray(self.ik.fk(self.q)[0], dtype=float).copy()
        self._ref, self._cref = self.ee.copy(), self.ee.copy()
        self._was_closed = False
        self._intent: str | None = None
        self._wished: str | None = None  # the last unoffered target reported (once per episode)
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
        key = self._allowed_now
        if key is None or key[0] != self.state or key[1] != self.world.version or key[2] != self._spent:
            now = self.world.only_current(self._allowed[self.state]) - {self._spent}
            key = (self.state, self.world.version, self._spent, now)
            self._allowed_now = key
        return key[3]

    @property
    def spent(self) -> tuple[str, Constraint] | None:
        """The node just let go of or pressed and its fixture: not offered until the hand leaves it."""
        dest = self.spec.intents[self.state].get(self._spent) if self._spent else None
        c = self._effective(dest) if dest is not None else None
        return None if c is None or self._spent is None else (self._spent, c)

    def _forget_spent(self, x: np.ndarray) -> None:
        spent = self.spent
        if spent is None or spent[1].left(x):
            self._spent = None

    def observe_states(self, states: Mapping[str, Any], t: float = 0.0) -> tuple[Event, ...]:
        """Observed object states (object -> state), e.g. from object recognition.

        When the current ACTION or INTERACTION acts on a node that is no longer current (the
        lock was seen open during the unlocking), it ends as if left: `leave` or `done`
        (reason "... now"), without an effect. Returns that event, if any.
        """
        if not self.world.observe(states, t):
            return ()
        self._cands = None
        info = self.spec.by_name[self.state]
        why = self.world.why_not(info.target) if info.target is not None else None
        if why is None or info.kind not in ("action", "interaction"):
            return ()
        trigger = "leave" if info.kind == "action" else "done"
        return (self.fire(Event(trigger, info.target, f"{why} now"), t),)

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
        c = self._placed.get(name)
        if c is not None and self.spec.by_name[name].kind == "interaction":
            # The controlled point is the held object's frame origin: the fixture acts on
            # (gripper - held_offset), i.e. it is translated by held_offset for the gripper.
            c = c.shifted(self.held_offset)
        return c

    def _enter(self, ref: np.ndarray) -> None:
        self._current = self._effective(self.state)
        self._axis = _approach_axis(self._current)
        self.detector.enter(self._current, ref)
        self._cands = None

    def candidates(self) -> Mapping[str, Constraint]:
        """Target node -> the fixture that intending it would switch on, from this state."""
        if self._cands is None:
            self._cands = {}
            for target, dest in self.spec.intents[self.state].items():
                if not self.world.current(target):
                    continue
                c = self._effective(dest)
                if c is not None:
                    self._cands[target] = c
        return self._cands

    def update_poses(self, poses: Mapping[str, Any]) -> None:
        """Observed object poses (node id -> position (3,) or 4x4) replace the current ones.

        All or nothing: every pose is checked and every fixture on it re-placed before any
        is applied. Raises InputError (nothing changed) on an unknown node or a bad pose.
        """
        checked = checked_poses(poses, self._poses)
        placed: dict[str, Constraint] = {}
        for node, a in checked.items():
            for name, c in self._base.items():
                if c.node == node:
                    try:
                        placed[name] = c.placed(a)
                    except (ValueError, ArithmeticError) as e:
                        raise InputError(f"pose of {node!r}: {e}") from None
        for node, a in checked.items():
            self._poses[node] = a
            self._positions[node] = a[:3, 3].copy()
        self._placed.update(placed)
        self._current = self._effective(self.state)
        self._axis = _approach_axis(self._current)
        self._cands = None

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
        now, x, g = checked_time(t), checked_hand(hand), checked_gripper(gripper)
        # observed states are a separate sensor, like poses: they apply in a hand-tracking gap
        seen = self.observe_states(states, now) if states and now is not None else ()
        if now is None or x is None or g is None or not checked_intent(intent):
            return self._hold(Event("gap", reason=self._bad_sample_reason(x, gripper)))
        t = now
        problem = sample_problem(x, g)
        if problem is not None:  # the same test and words as the recording readers
            return self._hold(Event("gap", reason=problem))
        closed = g >= CLOSED
        if self._spent is not None:
            self._forget_spent(x)
        allowed = self.allowed()
        predicted = self.intent_source.update(t, x, self.objects, allowed)
        want = intent if intent is not None else predicted
        t1 = perf_counter_ns()
        events = self._events(t, x, closed, want, allowed)
        if intent is None and not events:
            events = self._unoffered_wish(allowed)
        self._was_closed = closed
        t2 = perf_counter_ns()
        c = self._current
        cref = c.apply(x) if (self.fixtures and c is not None) else x.copy()
        t3 = perf_counter_ns()
        rows = c.rows(cref) if (self.use_rows and self.fixtures and c is not None) else None
        axis = self._axis if self.fixtures else None
        q = self.ik.step(self.q, cref, R_target=None, dt=self.dt, rows=rows, axis=axis)
        if not self._safe(q):
            self.holds += 1
            events = events + (Event("hold", reason="unsafe IK output"),)
            q = self.q
        else:
            self.q = np.array(q, dtype=float)
        self.ee = np.asarray(self.ik.fk(self.q)[0], dtype=float).copy()
        t4 = perf_counter_ns()
        if self.profile:
            self.timing = {"intent": t1 - t0, "fsm": t2 - t1, "constraint": t3 - t2, "ik": t4 - t3}
        self._ref, self._cref, self._intent = x, cref, want
        return StepResult(self.state, x, cref, self.q.copy(), self.ee.copy(), want, seen + events)

    @staticmethod
    def _bad_sample_reason(x: np.ndarray | None, gripper: Any) -> str:
        """The readers' words for a readable sample out of range (a gripper of 2.0), else "bad sample"."""
        if x is not None and isinstance(gripper, Real) and not isinstance(gripper, bool):
            try:
                problem = sample_problem(x, float(gripper))
            except (TypeError, ValueError, OverflowError):
                problem = None
            if problem is not None:
                return problem
        return "bad sample"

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
                why = self.world.why_not(want) if want in self._allowed[self.state] else None
                refused = Event("intend", want, why or "not allowed in " + self.state, applied=False)
                self.explanations.append(refused)
                return (refused,)
        if ev is None:
            return ()
        return (self.fire(ev, t, x),)

    def _unoffered_wish(self, allowed: frozenset[str]) -> tuple[Event, ...]:
        """A classifier confident about a target this state does not offer: say so, once.

        Sources with probabilities (`probs`, `trigger.p.on`: ClassifierIntent) only; the
        trigger never returns such a target (the FSM filter), so without this event the
        operator sees nothing happen and cannot tell why.
        """
        probs = getattr(self.intent_source, "probs", None)
        trig = getattr(self.intent_source, "trigger", None)
        if not probs or trig is None:
            return ()
        on = trig.p.on
        sure = [n for n, p in probs.items() if p >= on]
        if not sure or any(n in allowed for n in sure):
            self._wished = None
            return ()
        node = max(sure, key=lambda n: (probs[n], n))
        if node == self._wished or node == self.spec.by_name[self.state].target:
            return ()
        self._wished = node
        why = self.world.why_not(node) if node in self._allowed[self.state] else None
        ev = Event("intend", node, f"p({node}) = {probs[node]:.2f} >= {on:.2f}, but "
                   + (why or f"{node} is not a target from {self.state}"), applied=False)
        self.explanations.append(ev)
        return (ev,)

    def _grasp_nothing(self) -> tuple[Event, ...]:
        """The gripper closed in FREE_MOTION: nothing is intended, so nothing can be grasped."""
        best, best_d = None, math.inf
        for target in self.allowed():
            dest = self.spec.intents[self.state][target]
            c = self._effective(dest)
            if c is not None and not self.spec.by_name[dest].contact:
                d = float(np.linalg.norm(self.ee - c.goal))
                if d < best_d:
                    best, best_d = target, d
        near = f"; the nearest grasp point, of {best}, is {best_d * 100:.1f} cm away" if best else ""
        ev = Event("grasp", best, f"closed in {self.state}: no object is intended, so no capture zone "
                                  f"is active{near}", applied=False)
        self.explanations.append(ev)
        return (ev,)

    def fire(self, ev: Event, t: float, ref: np.ndarray | None = None) -> Event:
        """Offer an event to the machine; apply it if the state allows it, else count it."""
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
            self._spent = left.object if ev.trigger == "release" else left.target
        if ev.trigger == "done" and ev.reason == "complete" and left.effect is not None:
            obj, state = left.effect
            if self.world.set(obj, state, t, f"{left.label} done"):
                self._cands = None
        info = self.spec.by_name[self.state]
        if ev.trigger == "grasp" and info.object in self._positions:
            self.held_offset = self.ee - self._positions[info.object]
        elif ev.trigger == "release":
            self.held_offset = np.zeros(3)
        self.entered.append((float(t), self.state))
        self._enter(self._ref if ref is None else ref)
        return ev

    def _safe(self, q: Any) -> bool:
        """Finite, within position limits, within speed limits: one vector test per tick.

        A joint already beyond a limit (a q0 outside them) may stay where it is or move back
        towards the range (afford.ik's box drives it back at full speed), never further out.
        Comparisons with NaN are false and the limits are finite, so one `all` also
        rejects non-finite commands.
        """
        try:
            q = np.asarray(q, dtype=float)
        except (TypeError, ValueError, OverflowError):
            return False
        if q.shape != self.q.shape:
            return False
        lo, hi, step = self._limits
        d = q - self.q
        return bool(((q >= np.minimum(lo, self.q)) & (q <= np.maximum(hi, self.q))
                     & (d <= step) & (d >= -step)).all())

    def _hold(self, ev: Event) -> StepResult:
        self.holds += 1
        return StepResult(self.state, self._ref.copy(), self._cref.copy(), self.q.copy(),
                          self.ee.copy(), None, (ev,), hold=True)


def _approach_axis(c: Constraint | None) -> np.ndarray | None:
    """Fingers along -axis in funnel states (PAPER.md §6), yaw left free; None (nominal) elsewhere."""
    return np.asarray(c.axis, dtype=float) if isinstance(c, Funnel) else None
