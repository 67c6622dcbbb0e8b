"""The supervisor specification: one type, built by the compiler, loaded and checked by the run time.

`SupervisorSpec` is the content of `supervisor.json` (docs/artefacts.md). The compiler builds
it from the affordance graph (`afford.compiler.supervisor_rules`); the run time, the
experiment and the diagrams read it back with `SupervisorSpec.from_dict`, which checks every
field, and then ask it questions (`kind_of`, `target_of`, `intents`), never parse state names.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Mapping

from afford.errors import DataError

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
            DataError: a missing or wrong field, an unknown state, kind or trigger.
        """
        return _from_dict(spec, source)


def parse_spec(spec: Mapping[str, Any], source: str | None = None) -> SupervisorSpec:
    """`SupervisorSpec.from_dict`, the name the run time has used."""
    return _from_dict(spec, source)


def _opt_str(v: Any) -> str | None:
    return None if v is None else str(v)


def _from_dict(spec: Mapping[str, Any], source: str | None) -> SupervisorSpec:
    def bad(msg: str) -> DataError:
        return DataError(f"supervisor spec: {msg}", file=source)

    if not isinstance(spec, Mapping):
        raise bad("expected a JSON object")
    if spec.get("format", 1) != 1:
        raise bad(f"format {spec.get('format')!r} is not supported (expected 1)")
    states: list[StateSpec] = []
    names: set[str] = set()
    for s in spec.get("states") or ():
        try:
            info = StateSpec(str(s["name"]), str(s["kind"]), _opt_str(s.get("object")),
                             _opt_str(s.get("target")), _opt_str(s.get("label")), s.get("constraint"))
        except (KeyError, TypeError, AttributeError) as e:
            raise bad(f"a state lacks {e}") from None
        try:
            info = _with_world(info, s)
        except (KeyError, TypeError, AttributeError, ValueError) as e:
            raise bad(f"state {info.name!r}: 'effect' must be {{object, state}} ({e})") from None
        if info.kind not in KINDS:
            raise bad(f"state {info.name!r} has unknown kind {info.kind!r}")
        if info.name in names:
            raise bad(f"state {info.name!r} is defined twice")
        names.add(info.name)
        states.append(info)
    initial = spec.get("initial")
    if initial not in names:
        raise bad(f"initial state {initial!r} is not among the states")
    transitions: list[TransitionSpec] = []
    for tr in spec.get("transitions") or ():
        try:
            trig, src, dst, tgt = str(tr["trigger"]), tr["source"], tr["dest"], tr.get("target")
        except (KeyError, TypeError, AttributeError) as e:
            raise bad(f"a transition lacks {e}") from None
        if trig not in TRIGGERS:
            raise bad(f"unknown trigger {trig!r}")
        for name in (src, dst):
            if name not in names:
                raise bad(f"transition {trig!r} names unknown state {name!r}")
        if trig == "intend" and tgt is None:
            raise bad(f"intend transition {src!r} -> {dst!r} has no target")
        label = tr.get("label") if trig == "intend" else None
        transitions.append(TransitionSpec(trig, str(src), str(dst), _opt_str(tgt), _opt_str(label)))
    objects = tuple(spec.get("objects") or ())
    initial_states = _initial_states(spec.get("initial_states"), objects, bad)
    for info in states:
        if info.effect is not None and (info.effect[0], info.effect[1]) not in _node_states(objects):
            raise bad(f"state {info.name!r}: effect names {info.effect[0]}.{info.effect[1]}, which is no object node")
    return SupervisorSpec(
        scene=str(spec.get("scene", "")), robot=str(spec.get("robot", "")), arm=str(spec.get("arm", "left")),
        states=tuple(states), transitions=tuple(transitions), objects=objects,
        initial=str(initial), source=_opt_str(spec.get("source")), sha256=_opt_str(spec.get("sha256")),
        initial_states=initial_states,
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


def _initial_states(raw: Any, objects: tuple[Mapping[str, Any], ...], bad) -> dict[str, str]:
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
