"""The supervisor specification, generated from the affordance graph by the paper's rules.

FREE_MOTION (initial); ACTION(X) per robot -> X edge; FREE_MOTION(X) per X the robot can hold
(the target of an edge whose label is not one of the robot's `contact` actions);
INTERACTION(X, Y) per X -> Y edge with X held. Transitions of six kinds only:
intend (FREE_MOTION -> ACTION, FREE_MOTION(X) -> INTERACTION), grasp, leave, release, done.
A contact action's ACTION(X) has no grasp: it leaves to FREE_MOTION with `done` (the job is
done) or `leave`. A state whose slot says `becomes: S` carries the effect (object, S).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from typing import Any

import networkx as nx

from afford.compiler.affordance_graph import facets, holdable
from afford.compiler.fixtures import constraint_spec, mat, vec
from afford.compiler.gcpause import gc_paused
from afford.scene.model import Scene, Slot
from afford.spec.robot_spec import RobotModelSpec
from afford.spec.supervisor_spec import FREE_MOTION, StateSpec, SupervisorSpec, TransitionSpec


def _names(kind: str, pairs: Sequence[tuple[str | None, str, str]]) -> list[str]:
    """State names for (held, target, label) triples; the label joins only where needed."""
    base = [_base_name(kind, held, target) for held, target, _ in pairs]
    counts = Counter(base)
    out = []
    for name, (_, _, label) in zip(base, pairs):
        out.append(name if counts[name] == 1 else f"{name[:-1]}:{label})")
    return out


def _base_name(kind: str, held: str | None, target: str | None) -> str:
    if kind == "action":
        return f"ACTION({target})"
    if kind == "holding":
        return f"FREE_MOTION({held})"
    return f"INTERACTION({held}, {target})"


def compile_supervisor(graph: nx.MultiDiGraph[str], scene: Scene) -> SupervisorSpec:
    """Generate the supervisor specification of a scene from its affordance graph."""
    with gc_paused():
        return _compile(graph, scene)


def _compile(graph: nx.MultiDiGraph[str], scene: Scene) -> SupervisorSpec:
    by_id = {f.id: f for f in facets(scene)}
    poses = {obj.name: obj.pose for obj in scene.objects}
    robot = scene.robot.name
    states = [StateSpec(FREE_MOTION, "free_motion")]
    transitions: list[TransitionSpec] = []

    fixtures: dict[tuple[str, str], dict[str, Any]] = {}  # many states share a target's slot: resolve once
    slot_index: dict[str, dict[str, Slot]] = {}  # per target, its slots by label (the first of each, as Facet.slot)

    def slot_of(target: str, label: str) -> Slot | None:
        if target not in slot_index:
            index: dict[str, Slot] = {}
            for s in by_id[target].slots:
                index.setdefault(s.label, s)
            slot_index[target] = index
        return slot_index[target].get(label)

    def effect(target: str, label: str) -> tuple[str, str] | None:
        slot = slot_of(target, label)
        return None if slot is None or slot.becomes is None else (by_id[target].object, slot.becomes)

    def fixture(target: str, label: str) -> dict[str, Any]:
        key = (target, label)
        if key not in fixtures:
            slot = slot_of(target, label)
            assert slot is not None, key
            fixtures[key] = constraint_spec(target, label, slot.constraint, poses[by_id[target].object])
        return fixtures[key]

    robot_edges = [(None, v, k) for _, v, k in graph.out_edges(robot, keys=True)]
    contact = set(scene.robot.contact)
    for name, (_, x, label) in zip(_names("action", robot_edges), robot_edges):
        states.append(StateSpec(name, "action", None, x, label, fixture(x, label),
                                contact=label in contact, effect=effect(x, label)))
        transitions.append(TransitionSpec("intend", FREE_MOTION, name, x, label))
        if label in contact:
            transitions.append(TransitionSpec("done", name, FREE_MOTION))
            transitions.append(TransitionSpec("leave", name, FREE_MOTION))
    held = holdable(scene, graph)
    holding = {x: _base_name("holding", x, None) for x in held}
    action_names: dict[str | None, list[str]] = {s.target: [] for s in states if s.kind == "action"}
    for s in states[1:]:
        if not s.contact:
            action_names[s.target].append(s.name)
    for x in held:
        states.append(StateSpec(holding[x], "holding", x))
        for a in action_names[x]:
            transitions.append(TransitionSpec("grasp", a, holding[x]))
            transitions.append(TransitionSpec("leave", a, FREE_MOTION))
        transitions.append(TransitionSpec("release", holding[x], FREE_MOTION))
    for x in held:
        edges = [(x, y, k) for _, y, k in graph.out_edges(x, keys=True)]
        for name, (_, y, label) in zip(_names("interaction", edges), edges):
            states.append(StateSpec(name, "interaction", x, y, label, fixture(y, label), effect=effect(y, label)))
            transitions.append(TransitionSpec("intend", holding[x], name, y, label))
            transitions.append(TransitionSpec("done", name, holding[x]))
    objects = tuple(
        {"id": f.id, "object": f.object, "state": f.state, "position": vec(poses[f.object].position),
         "rotation": mat(poses[f.object].rotation())}
        for f in by_id.values()
    )
    transitions = _ordered(states, transitions)
    initial_states = {obj.name: obj.initial for obj in scene.objects if obj.stateful and obj.initial}
    r = scene.robot
    model = None if r.urdf is None or r.tool is None else RobotModelSpec(r.urdf, r.tool, r.joints, r.tool_offset)
    return SupervisorSpec(scene.name, robot, r.arm, tuple(states), tuple(transitions), objects,
                          source=scene.source, sha256=scene.sha256, initial_states=initial_states, robot_model=model)


def _ordered(states: list[StateSpec], transitions: list[TransitionSpec]) -> list[TransitionSpec]:
    """Transitions grouped by source state in state order, so a reader sees each state's exits together."""
    rank = {s.name: i for i, s in enumerate(states)}
    return sorted(transitions, key=lambda t: rank[t.source])  # stable: keeps rule order within a state
