"""A pytransitions Machine from supervisor data: names are data, conditions are closures.

`auto_transitions` is off, so the machine has exactly the transitions the rules give, and
an event the current state does not allow raises `transitions.MachineError`.
"""

from __future__ import annotations

from typing import Any, Mapping

from transitions import EventData, Machine


class _TargetIs:
    """Condition of an `intend` transition: the event names this transition's target."""

    __slots__ = ("label", "target")

    def __init__(self, target: str, label: str | None):
        self.target, self.label = target, label

    def __call__(self, event: EventData) -> bool:
        if event.kwargs.get("target") != self.target:
            return False
        label = event.kwargs.get("label")
        return label is None or label == self.label


def machine_config(spec: Mapping[str, Any]) -> dict[str, Any]:
    """Keyword arguments of `transitions.Machine` for a supervisor.json dict."""
    transitions = []
    for t in spec["transitions"]:
        entry: dict[str, Any] = {"trigger": t["trigger"], "source": t["source"], "dest": t["dest"]}
        if t["trigger"] == "intend":
            entry["conditions"] = [_TargetIs(t["target"], t.get("label"))]
        transitions.append(entry)
    return {
        "states": [s["name"] for s in spec["states"]],
        "transitions": transitions,
        "initial": spec["initial"],
        "auto_transitions": False,
        "send_event": True,
        "ignore_invalid_triggers": False,
    }


def build_machine(spec: Mapping[str, Any], model: Any = None) -> Machine:
    """The supervisor's state machine; drive it with `machine.model.trigger("intend", target=X)`."""
    config = machine_config(spec)
    if model is None:
        return Machine(**config)
    return Machine(model=model, **config)
