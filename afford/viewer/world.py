"""What the viewer draws at one instant, and how a log or a live tick gives it.

A `Frame` is one tick seen from outside: the state, the three points (operator reference,
constrained reference, gripper), the arm's joints, the intention and its probabilities,
the events, where every object is and the state each stateful object is in (with why it
last changed). `World` holds what does not change (the compiled states, their fixtures, the
objects' nominal poses) and turns a log into frames with the replay's own rule for objects
(afford.sim.replay): a grasped object keeps its offset to the gripper while held and stays
where it was let go. The object states come from the log's `world` column through the run
time's own ObjectStates; a log without it (a live session log, an older simulate log) gets
them from the declared effects of its `done` events, as the supervisor applies them
(observations are then not in the log, and not shown).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from afford.constraints import Constraint, from_spec
from afford.errors import DataError
from afford.runtime.world_state import ObjectStates
from afford.spec.supervisor_spec import SupervisorSpec, parse_spec
from afford.viewer.log_track import LogTrack


@dataclass(frozen=True, eq=False)
class Frame:
    """One tick, as the viewer shows it.

    Attributes:
        t: time [s]; state: the supervisor state after the tick.
        ref, cref, ee: operator reference, constrained reference, gripper (3,) [m, base].
        q: the teleoperated arm's 7 joints [rad]; gripper: 0 open .. 1 closed.
        intent: the intended target node or None; probs: target -> probability.
        events: this tick's events as text (`!` marks a refused one); why: their reasons.
        objects: node id -> (3,) position of its object [m, base].
        held_offset: gripper - held object's origin [m] (zeros when nothing is held).
        object_states: stateful object -> its state; object_why: stateful object -> why it
            is in that state ("unlock done at 3.20 s", "observed at 0.00 s", "initial").
        poses: object name -> its measured 4x4 pose (base <- object), from a physics log;
            those objects are drawn so, turned as measured (empty without the physics).
    """

    t: float
    state: str
    ref: np.ndarray
    cref: np.ndarray
    ee: np.ndarray
    q: np.ndarray
    gripper: float = 0.0
    intent: str | None = None
    probs: Mapping[str, float] = field(default_factory=dict)
    events: tuple[str, ...] = ()
    why: tuple[str, ...] = ()
    objects: Mapping[str, np.ndarray] = field(default_factory=dict)
    held_offset: np.ndarray = field(default_factory=lambda: np.zeros(3))
    object_states: Mapping[str, str] = field(default_factory=dict)
    object_why: Mapping[str, str] = field(default_factory=dict)
    poses: Mapping[str, np.ndarray] = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class Slot:
    """One slot's fixture: the node it is on, its label, and the constraint in the nominal pose."""

    key: str
    node: str
    label: str | None
    constraint: Constraint


class World:
    """The fixed part of a scene as the viewer needs it.

    Args:
        spec: the compiled supervisor dict (docs/artefacts.md), or a Supervisor's parsed `spec`.
    """

    def __init__(self, spec: Mapping[str, Any] | SupervisorSpec):
        self.spec: SupervisorSpec = spec if isinstance(spec, SupervisorSpec) else parse_spec(spec)
        self.nominal: dict[str, np.ndarray] = {}
        self.object_of: dict[str, str] = {}  # node id -> object name
        self.node_state: dict[str, str | None] = {}
        for o in self.spec.objects:
            pose = np.eye(4)
            pose[:3, :3] = np.asarray(o.get("rotation", np.eye(3)), dtype=float)
            pose[:3, 3] = np.asarray(o["position"], dtype=float)
            node = str(o["id"])
            self.nominal[node] = pose
            self.object_of[node] = str(o.get("object", node))
            self.node_state[node] = o.get("state")
        self.stateful: dict[str, list[str]] = {}  # object -> its states, in scene order
        for node, state in self.node_state.items():
            if state is not None:
                self.stateful.setdefault(self.object_of[node], []).append(str(state))
        # one fixture per slot (node, label, kind), and which slot each state switches on
        self.slots: dict[str, Slot] = {}
        self.slot_of_state: dict[str, str] = {}
        for name, s in self.spec.by_name.items():
            if s.constraint is None:
                continue
            c = from_spec(s.constraint)
            node = str(s.constraint.get("node", "")) or str(s.target or "")
            key = f"{node}/{s.constraint.get('label') or s.label}/{s.constraint.get('type')}"
            self.slots.setdefault(key, Slot(key, node, s.label, c))
            self.slot_of_state[name] = key

    @property
    def states(self) -> list[str]:
        return list(self.spec.by_name)

    def objects(self) -> list[str]:
        """Object names, in scene order (a stateful object's nodes share one)."""
        return list(dict.fromkeys(self.object_of.values()))

    def fixture(self, key: str, positions: Mapping[str, np.ndarray],
                poses: Mapping[str, np.ndarray] | None = None) -> Constraint:
        """A slot's fixture on its object where the object is now (turned with it when its
        measured pose is in `poses`, object name -> 4x4)."""
        slot = self.slots[key]
        c = slot.constraint
        measured = (poses or {}).get(self.object_of.get(slot.node, slot.node))
        pos = positions.get(slot.node)
        if slot.node not in self.nominal:
            return c
        pose = self.nominal[slot.node].copy()
        if measured is not None:
            pose = np.asarray(measured, dtype=float)
        elif pos is None or np.allclose(pose[:3, 3], pos):
            return c
        else:
            pose[:3, 3] = pos
        try:
            return c.placed(pose)
        except ValueError:  # a fixture without local parts stays where it was compiled
            return c

    def active_fixture(self, frame: Frame) -> Constraint | None:
        """The fixture of the frame's state as applied (shifted to the held point in interactions)."""
        key = self.slot_of_state.get(frame.state)
        if key is None:
            return None
        c = self.fixture(key, frame.objects, frame.poses)
        if self.spec.by_name[frame.state].kind == "interaction":
            c = c.shifted(np.asarray(frame.held_offset, dtype=float))
        return c

    def held(self, state: str) -> str | None:
        """The node held in `state` (holding and interaction states), else None."""
        s = self.spec.by_name.get(state)
        return s.object if s is not None and s.kind in ("holding", "interaction") else None

    def frames(self, track: LogTrack, poses: list[dict[str, np.ndarray]] | None = None) -> list[Frame]:
        """A log as frames, moving a held object with the gripper (the replay's world rule).

        poses: a physics log's measured poses per row (afford.sim.logged_poses); the objects
        they name are where they were measured, held or not.

        Raises:
            DataError: the log's `world` column names an object or state not in this scene,
                or `poses` an object the scene does not have.
        """
        if poses:
            strangers = sorted(set(poses[0]) - set(self.object_of.values()))
            if strangers or len(poses) != len(track):
                raise DataError(f"the measured poses name {', '.join(strangers)}, not in this scene" if strangers
                                else f"{len(poses)} rows of measured poses for {len(track)} ticks", file=track.source)
        pos = {k: v[:3, 3].copy() for k, v in self.nominal.items()}
        offset = np.zeros(3)
        held: str | None = None
        states = ObjectStates(self.spec)
        out = []
        for k in range(len(track)):
            state = track.state[k]
            now = self.held(state) if state in self.spec.by_name else None
            if now is not None and now != held and now in pos:
                ee_before = track.ee[k - 1] if k else track.ee[k]
                offset = ee_before - pos[now]  # the supervisor takes it at the grasp tick
            if now is not None and now in pos:
                for node in self._nodes_of(now):
                    pos[node] = track.ee[k] - offset
            elif held is not None:
                offset = np.zeros(3)
            held = now
            measured = poses[k] if poses else {}
            for obj, T in measured.items():
                for node in self._nodes_of(obj):
                    pos[node] = T[:3, 3].copy()
            self._follow_states(states, track, k)
            intent = track.intent[k] or None
            out.append(Frame(
                t=float(track.t[k]), state=state, ref=track.ref[k], cref=track.cref[k],
                ee=track.ee[k], q=track.q[k], gripper=float(track.gripper[k]), intent=intent,
                probs=track.probs[k], events=track.events[k], why=track.why[k],
                objects={n: p.copy() for n, p in pos.items()}, held_offset=offset.copy(),
                object_states=dict(states.view), object_why=why_of(states), poses=measured))
        return out

    def _follow_states(self, states: ObjectStates, track: LogTrack, k: int) -> None:
        """Apply tick k's object state changes: the log's `world`, else the effects of `done`."""
        t = float(track.t[k])
        before = self.spec.by_name.get(track.state[k - 1] if k else self.spec.initial)
        effect = None
        if before is not None and before.effect is not None and "done" in track.events[k]:
            i = track.events[k].index("done")
            if track.world is not None or (i < len(track.why[k]) and track.why[k][i] == "complete"):
                effect = (before.effect, f"{before.label} done")
        if track.world is None:
            if effect is not None:
                states.set(effect[0][0], effect[0][1], t, effect[1])
            return
        for obj, st in track.world[k].items():
            if st not in self.stateful.get(obj, ()):
                known = ", ".join(f"{o} ({'/'.join(s)})" for o, s in self.stateful.items()) or "none"
                raise DataError(f"the world column at t = {t:g} s names {obj}={st}, which this scene "
                                f"does not have (stateful objects: {known})", file=track.source)
            why = effect[1] if effect is not None and effect[0] == (obj, st) else "observed"
            states.set(obj, st, t, why)

    def _nodes_of(self, node: str) -> list[str]:
        obj = self.object_of.get(node, node)
        return [n for n, o in self.object_of.items() if o == obj]


def why_of(states: ObjectStates) -> dict[str, str]:
    """Stateful object -> why it is in its state now: its last change, else "initial"."""
    out = {obj: "initial" for obj in states.view}
    for t, obj, _state, why in states.changes:
        out[obj] = f"{why} at {t:.2f} s"
    return out


def frame_from_step(result: Any, t: float, objects: Mapping[str, Any], gripper: float = 0.0,
                    probs: Mapping[str, float] | None = None,
                    held_offset: Any = None, object_states: Mapping[str, str] | None = None,
                    object_why: Mapping[str, str] | None = None) -> Frame:
    """A Frame from one `Supervisor.step` result (afford.runtime.result.StepResult).

    Copies every array, so the control loop may reuse its buffers after the call.
    """
    return Frame(
        t=float(t), state=str(result.state), ref=np.array(result.reference, dtype=float),
        cref=np.array(result.constrained, dtype=float), ee=np.array(result.ee, dtype=float),
        q=np.array(result.q, dtype=float), gripper=float(gripper), intent=result.intent,
        probs=dict(probs or {}), events=tuple(str(e) for e in result.events),
        why=tuple(e.reason for e in result.events),
        objects={str(k): np.array(v, dtype=float)[:3] if np.ndim(v) == 1
                 else np.array(v, dtype=float)[:3, 3] for k, v in objects.items()},
        held_offset=np.zeros(3) if held_offset is None else np.array(held_offset, dtype=float),
        object_states=dict(object_states or {}), object_why=dict(object_why or {}))
