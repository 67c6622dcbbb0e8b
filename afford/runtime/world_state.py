"""The state each stateful object is in at run time, and which graph nodes that makes current.

The compiler gives a stateful object one graph node per state (`lock.closed`, `lock.open`).
At run time only the node of the object's current state exists for the operator: an
intention, a fixture or a candidate on another node is not offered. The current state
starts at the scene's `initial` (supervisor.json `initial_states`), is set by the caller's
observations (`Supervisor.step(..., states={"lock": "open"})`, the recognition of the
paper's §III-A), and by the declared effect of a completed action (`becomes`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from types import MappingProxyType
from typing import Any

from afford.errors import InputError
from afford.spec.supervisor_spec import SupervisorSpec


class ObjectStates:
    """Current state per stateful object, with a change log and a version for caches."""

    def __init__(self, spec: SupervisorSpec):
        self._initial = dict(spec.initial_states)
        self._node: dict[str, tuple[str, str | None]] = {}
        self._states: dict[str, list[str]] = {}
        for o in spec.objects:
            obj, state = str(o.get("object", o["id"])), o.get("state")
            self._node[str(o["id"])] = (obj, None if state is None else str(state))
            if state is not None:
                self._states.setdefault(obj, []).append(str(state))
        self.reset()

    def reset(self) -> None:
        self._current = dict(self._initial)
        self.view: Mapping[str, str] = MappingProxyType(self._current)
        self.version = 0
        self.changes: list[tuple[float, str, str, str]] = []  # (t, object, state, why)

    def __getitem__(self, obj: str) -> str:
        return self._current[obj]

    def current(self, node: str) -> bool:
        """Whether a graph node is offered now: stateless, or its object is in its state."""
        obj, state = self._node.get(node, (node, None))
        return state is None or self._current.get(obj) == state

    def why_not(self, node: str) -> str | None:
        """Why a node is not offered ('lock is open, not closed'), or None when it is."""
        obj, state = self._node.get(node, (node, None))
        if state is None or self._current.get(obj) == state:
            return None
        return f"{obj} is {self._current.get(obj)}, not {state}"

    def only_current(self, nodes: Iterable[str]) -> frozenset[str]:
        return frozenset(n for n in nodes if self.current(n))

    def set(self, obj: str, state: str, t: float, why: str) -> bool:
        """Put an object in a state; True when that changed anything."""
        if self._current.get(obj) == state:
            return False
        self._current[obj] = state
        self.version += 1
        self.changes.append((float(t), obj, state, why))
        return True

    def observe(self, states: Mapping[str, Any], t: float) -> bool:
        """Observed states (object -> state name); unknown objects or states are refused whole.

        Raises:
            InputError: an object that has no states, or a state it does not have.
        """
        if not isinstance(states, Mapping):
            raise InputError(f"observed states must be a mapping object -> state, not {type(states).__name__}; "
                             "pass e.g. {'lock': 'open'}")
        checked = []
        for obj, state in states.items():
            if obj not in self._states:
                known = ", ".join(sorted(self._states)) or "none in this scene"
                raise InputError(f"observed state of {obj!r}: it is not a stateful object; name one of {known}")
            if state not in self._states[obj]:
                raise InputError(f"observed state of {obj!r}: {state!r} is not one of its states "
                                 f"({', '.join(self._states[obj])}); give one of them")
            checked.append((obj, str(state)))
        changed = False
        for obj, state in checked:
            changed |= self.set(obj, state, t, "observed")
        return changed
