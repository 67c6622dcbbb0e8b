"""The supervisor's state machine, built from the compiled specification's data only.

The spec is the dict of docs/artefacts.md (`supervisor.json`, `SupervisorSpec.to_dict()`, or
a generated module's `SPEC`). `parse_spec` checks it and indexes it for the tick; the Machine
itself is `afford.spec.machine.build_machine`'s, the one the generated modules use too.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

from afford.errors import DataError

KINDS = ("free_motion", "action", "holding", "interaction")
TRIGGERS = ("intend", "grasp", "leave", "release", "done")


@dataclass(frozen=True)
class StateInfo:
    """One supervisor state: its name, kind, held object, target node, label, constraint dict."""

    name: str
    kind: str
    object: str | None
    target: str | None
    label: str | None
    constraint: Mapping[str, Any] | None


@dataclass(frozen=True)
class MachineSpec:
    """The checked content of a spec dict, with the tables the run time looks up per tick.

    Attributes:
        states: name -> StateInfo, in file order.
        transitions: (trigger, source, dest, target) tuples, in file order.
        initial: the initial state's name.
        triggers: state name -> the triggers it allows.
        intents: state name -> {target node: destination state}, first in file order.
    """

    scene: str
    arm: str
    initial: str
    states: Mapping[str, StateInfo]
    transitions: tuple[tuple[str, str, str, str | None], ...]
    triggers: Mapping[str, frozenset[str]]
    intents: Mapping[str, Mapping[str, str]]
    objects: tuple[Mapping[str, Any], ...]


def parse_spec(spec: Mapping[str, Any], source: str | None = None) -> MachineSpec:
    """Check a spec dict and index it.

    Raises:
        DataError: a missing or wrong field, an unknown state, kind or trigger.
    """
    def bad(msg: str) -> DataError:
        return DataError(f"supervisor spec: {msg}", file=source)

    if not isinstance(spec, Mapping):
        raise bad("expected a JSON object")
    if spec.get("format", 1) != 1:
        raise bad(f"format {spec.get('format')!r} is not supported (expected 1)")
    states: dict[str, StateInfo] = {}
    for s in spec.get("states") or ():
        try:
            info = StateInfo(str(s["name"]), str(s["kind"]), s.get("object"), s.get("target"),
                             s.get("label"), s.get("constraint"))
        except (KeyError, TypeError) as e:
            raise bad(f"a state lacks {e}") from None
        if info.kind not in KINDS:
            raise bad(f"state {info.name!r} has unknown kind {info.kind!r}")
        if info.name in states:
            raise bad(f"state {info.name!r} is defined twice")
        states[info.name] = info
    initial = spec.get("initial")
    if initial not in states:
        raise bad(f"initial state {initial!r} is not among the states")
    transitions = []
    triggers: dict[str, set[str]] = {n: set() for n in states}
    intents: dict[str, dict[str, str]] = {n: {} for n in states}
    for tr in spec.get("transitions") or ():
        try:
            trig, src, dst, tgt = str(tr["trigger"]), tr["source"], tr["dest"], tr.get("target")
        except (KeyError, TypeError) as e:
            raise bad(f"a transition lacks {e}") from None
        if trig not in TRIGGERS:
            raise bad(f"unknown trigger {trig!r}")
        for name in (src, dst):
            if name not in states:
                raise bad(f"transition {trig!r} names unknown state {name!r}")
        if trig == "intend":
            if tgt is None:
                raise bad(f"intend transition {src!r} -> {dst!r} has no target")
            intents[src].setdefault(str(tgt), dst)  # the first in file order wins
        transitions.append((trig, src, dst, None if tgt is None else str(tgt)))
        triggers[src].add(trig)
    return MachineSpec(
        scene=str(spec.get("scene", "")), arm=str(spec.get("arm", "left")), initial=initial,
        states=states, transitions=tuple(transitions),
        triggers={k: frozenset(v) for k, v in triggers.items()},
        intents={k: dict(v) for k, v in intents.items()},
        objects=tuple(spec.get("objects") or ()),
    )
