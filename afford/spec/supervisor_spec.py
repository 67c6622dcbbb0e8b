"""The supervisor specification: one type, built by the compiler, loaded and checked by the run time.

`SupervisorSpec` is the content of `supervisor.json` (docs/artefacts.md). The compiler builds
it from the affordance graph (`afford.compiler.supervisor_rules`); the run time, the
experiment and the diagrams read it back with `SupervisorSpec.from_dict`, which checks every
field, and then ask it questions (`kind_of`, `target_of`, `intents`), never parse state names.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Callable, Mapping

from afford.constraints.spec_bounds import check_constraint, point3, rotation, text
from afford.errors import DataError
from afford.spec.robot_spec import RobotModelSpec, check_robot_arm, read_robot_model
from afford.untrusted.describe import describe

FREE_MOTION = "FREE_MOTION"
KINDS = ("free_motion", "action", "holding", "interaction")
TRIGGERS = ("intend", "grasp", "leave", "release", "done")


@dataclass(frozen=True, slots=True)
class StateSpec:
    """One state: its name, kind, held object node, target node, affordance label, fixture dict.

    `contact` marks an ACTION(X) of a robot action that does not carry X (it ends with `done`);
    `effect` is (object, state): the object's state once this state's action is done.
    Both are written to supervisor.json only when set, so older readers see what they knew.
    """

    name: str
    kind: str
    object: str | None = None
    target: str | None = None
    label: str | None = None
    constraint: Mapping[str, Any] | None = field(default=None, compare=True, hash=False)
    contact: bool = False
    effect: tuple[str, str] | None = None

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"name": self.name, "kind": self.kind, "object": self.object, "target": self.target,
                             "label": self.label, "constraint": None if self.constraint is None else dict(self.constraint)}
        if self.contact:
            d["contact"] = True
        if self.effect is not None:
            d["effect"] = {"object": self.effect[0], "state": self.effect[1]}
        return d


@dataclass(frozen=True, slots=True)
class TransitionSpec:
    """One transition; `target` and `label` only for `intend`."""

    trigger: str
    source: str
    dest: str
    target: str | None = None
    label: str | None = None

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"trigger": self.trigger, "source": self.source, "dest": self.dest}
        if self.trigger == "intend":
            d["target"] = self.target
            d["label"] = self.label
        return d


@dataclass(frozen=True)
class SupervisorSpec:
    """The whole supervisor as data: the shape of supervisor.json (see docs/artefacts.md)."""

    scene: str
    robot: str
    arm: str
    states: tuple[StateSpec, ...]
    transitions: tuple[TransitionSpec, ...]
    objects: tuple[Mapping[str, Any], ...] = field(default=(), hash=False)
    initial: str = FREE_MOTION
    source: str | None = None
    sha256: str | None = None
    # stateful object -> the state it is in at start (the scene's `initial`)
    initial_states: Mapping[str, str] = field(default_factory=dict, hash=False)
    # a robot given by its URDF (None: a known robot, named by `robot`)
    robot_model: RobotModelSpec | None = None

    @cached_property
    def by_name(self) -> Mapping[str, StateSpec]:
        """State name -> state, in file order."""
        return {s.name: s for s in self.states}

    def state(self, name: str) -> StateSpec:
        return self.by_name[name]

    def kind_of(self, name: str) -> str:
        return self.by_name[name].kind

    def target_of(self, name: str) -> str | None:
        return self.by_name[name].target

    @cached_property
    def triggers(self) -> Mapping[str, frozenset[str]]:
        """State name -> the triggers it allows."""
        out: dict[str, set[str]] = {s.name: set() for s in self.states}
        for t in self.transitions:
            out[t.source].add(t.trigger)
        return {k: frozenset(v) for k, v in out.items()}

    @cached_property
    def intents(self) -> Mapping[str, Mapping[str, str]]:
        """State name -> {target node: destination state}; the first in file order wins."""
        out: dict[str, dict[str, str]] = {s.name: {} for s in self.states}
        for t in self.transitions:
            if t.trigger == "intend" and t.target is not None:
                out[t.source].setdefault(t.target, t.dest)
        return out

    def to_dict(self) -> dict[str, Any]:
        return {
            "format": 1,
            "scene": self.scene,
            "source": self.source,
            "sha256": self.sha256,
            "robot": self.robot,
            "arm": self.arm,
            **({} if self.robot_model is None else {"robot_model": self.robot_model.to_dict()}),
            "initial": self.initial,
            "initial_states": dict(self.initial_states),
            "auto_transitions": False,
            "objects": [dict(o) for o in self.objects],
            "states": [s.to_dict() for s in self.states],
            "transitions": [t.to_dict() for t in self.transitions],
        }

    @classmethod
    def from_dict(cls, spec: Mapping[str, Any], source: str | None = None) -> SupervisorSpec:
        """Check a spec dict (supervisor.json, a generated module's SPEC) and build the spec.

        Raises:
            DataError: a missing or wrong field (every field is checked: types, finite
                numbers within afford.constraints.spec_bounds, rotations), an unknown
                state, kind or trigger, more states/transitions/objects than the bounds.
        """
        return _from_dict(spec, source)


def parse_spec(spec: Mapping[str, Any], source: str | None = None) -> SupervisorSpec:
    """`SupervisorSpec.from_dict`, the name the run time has used."""
    return _from_dict(spec, source)


MAX_STATES = 100_000  # far beyond any scene the compiler's own bounds let through
MAX_TRANSITIONS = 1_000_000
MAX_OBJECTS = 10_000


def _from_dict(spec: Mapping[str, Any], source: str | None) -> SupervisorSpec:
    def bad(msg: str) -> DataError:
        return DataError(f"supervisor spec: {msg}", file=source)

    if not isinstance(spec, Mapping):
        raise bad("expected a JSON object")
    fmt = spec.get("format", 1)
    if isinstance(fmt, bool) or fmt != 1:
        raise bad(f"format {describe(fmt)} is not supported; expected 1")
    try:
        return _build(spec)
    except ValueError as e:
        raise bad(str(e)) from None


def _items(v: Any, what: str, limit: int) -> list[Any]:
    if v is None:
        return []
    if not isinstance(v, list):
        raise ValueError(f"{what} must be a list; found {describe(v)}")
    if len(v) > limit:
        raise ValueError(f"{what} has {len(v)} entries; at most {limit} are accepted")
    return v


def _fields(v: Any, what: str) -> Mapping[str, Any]:
    if not isinstance(v, Mapping):
        raise ValueError(f"{what} must be an object; found {describe(v)}")
    return v


def _build(spec: Mapping[str, Any]) -> SupervisorSpec:
    states: list[StateSpec] = []
    names: set[str] = set()
    for i, s in enumerate(_items(spec.get("states"), "states", MAX_STATES)):
        s = _fields(s, f"states[{i}]")
        if "name" not in s or "kind" not in s:
            raise ValueError(f"states[{i}] lacks {'name' if 'name' not in s else 'kind'}")
        name = text(s["name"], f"states[{i}].name", optional=False)
        kind = text(s["kind"], f"state {name!r}: kind", optional=False)
        if kind not in KINDS:
            raise ValueError(f"state {name!r} has unknown kind {kind!r}; expected one of {', '.join(KINDS)}")
        if name in names:
            raise ValueError(f"state {name!r} is defined twice")
        c = s.get("constraint")
        if c is not None:
            check_constraint(c, f"state {name!r}: constraint")
        names.add(str(name))
        info = StateSpec(str(name), kind, text(s.get("object"), f"state {name!r}: object"),
                         text(s.get("target"), f"state {name!r}: target"),
                         text(s.get("label"), f"state {name!r}: label"), c)
        try:
            info = _with_world(info, s)
        except (KeyError, TypeError, AttributeError, ValueError) as e:
            raise ValueError(f"state {name!r}: 'effect' must be {{object, state}} ({e})") from None
        states.append(info)
    initial = spec.get("initial")
    if not isinstance(initial, str) or initial not in names:
        raise ValueError(f"initial state {describe(initial)} is not among the states")
    transitions: list[TransitionSpec] = []
    for i, tr in enumerate(_items(spec.get("transitions"), "transitions", MAX_TRANSITIONS)):
        tr = _fields(tr, f"transitions[{i}]")
        missing = [k for k in ("trigger", "source", "dest") if k not in tr]
        if missing:
            raise ValueError(f"transitions[{i}] lacks {', '.join(missing)}")
        trig = text(tr["trigger"], f"transitions[{i}].trigger", optional=False)
        if trig not in TRIGGERS:
            raise ValueError(f"unknown trigger {trig!r}; expected one of {', '.join(TRIGGERS)}")
        src = text(tr["source"], f"transitions[{i}].source", optional=False)
        dst = text(tr["dest"], f"transitions[{i}].dest", optional=False)
        for name in (src, dst):
            if name not in names:
                raise ValueError(f"transition {trig!r} names unknown state {name!r}")
        tgt = text(tr.get("target"), f"transitions[{i}].target")
        if trig == "intend" and tgt is None:
            raise ValueError(f"intend transition {src!r} -> {dst!r} has no target")
        label = text(tr.get("label"), f"transitions[{i}].label") if trig == "intend" else None
        transitions.append(TransitionSpec(str(trig), str(src), str(dst), tgt, label))
    objects = []
    for i, o in enumerate(_items(spec.get("objects"), "objects", MAX_OBJECTS)):
        o = _fields(o, f"objects[{i}]")
        if "id" not in o or "position" not in o:
            raise ValueError(f"objects[{i}] lacks {'id' if 'id' not in o else 'position'}")
        text(o["id"], f"objects[{i}].id", optional=False)
        point3(o["position"], f"objects[{i}].position")
        if o.get("rotation") is not None:
            rotation(o["rotation"], f"objects[{i}].rotation")
        objects.append(o)
    initial_states = _initial_states(spec.get("initial_states"), tuple(objects), ValueError)
    for info in states:
        if info.effect is not None and (info.effect[0], info.effect[1]) not in _node_states(tuple(objects)):
            raise ValueError(f"state {info.name!r}: effect names {info.effect[0]}.{info.effect[1]}, which is no object node")
    robot = text(spec.get("robot"), "robot") or ""
    model = read_robot_model(spec.get("robot_model"))
    arm = check_robot_arm(robot, spec.get("arm"), model)
    return SupervisorSpec(
        scene=text(spec.get("scene"), "scene") or "", robot=robot, arm=arm, robot_model=model,
        states=tuple(states), transitions=tuple(transitions), objects=tuple(objects),
        initial=initial, source=text(spec.get("source"), "source", limit=8192),
        sha256=text(spec.get("sha256"), "sha256"), initial_states=initial_states,
    )


def _with_world(info: StateSpec, s: Mapping[str, Any]) -> StateSpec:
    """The optional `contact` and `effect` fields of a state dict (absent in older files)."""
    effect = s.get("effect")
    eff = None if effect is None else (str(effect["object"]), str(effect["state"]))
    contact = s.get("contact", False)
    if not isinstance(contact, bool):
        raise ValueError(f"contact must be true or false, not {contact!r}")
    if contact == info.contact and eff == info.effect:
        return info
    return StateSpec(info.name, info.kind, info.object, info.target, info.label, info.constraint, contact, eff)


def _node_states(objects: tuple[Mapping[str, Any], ...]) -> set[tuple[str, str]]:
    out = set()
    for o in objects:
        if isinstance(o, Mapping) and o.get("state") is not None:
            out.add((str(o.get("object")), str(o["state"])))
    return out


def _initial_states(raw: Any, objects: tuple[Mapping[str, Any], ...],
                    bad: Callable[[str], Exception]) -> dict[str, str]:
    """`initial_states`, checked against the object nodes; absent (an older file): each
    stateful object starts in its first state, the order the compiler writes them in."""
    known = _node_states(objects)
    first: dict[str, str] = {}
    for o in objects:
        if isinstance(o, Mapping) and o.get("state") is not None:
            first.setdefault(str(o.get("object")), str(o["state"]))
    if raw is None:
        return first
    if not isinstance(raw, Mapping):
        raise bad("initial_states must be an object {object: state}")
    out = {str(k): str(v) for k, v in raw.items()}
    for obj, state in out.items():
        if (obj, state) not in known:
            raise bad(f"initial_states: {obj}.{state} is no object node")
    missing = sorted(set(first) - set(out))
    if missing:
        raise bad(f"initial_states lacks the stateful object(s) {', '.join(missing)}")
    return out
