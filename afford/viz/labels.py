"""The words a figure or a text export shows for a node, a state, a transition, a constraint."""

from __future__ import annotations

from typing import Any, Mapping

# Supervisor state kinds in the order a legend lists them (the order of a run, left to right).
KIND_ORDER = ("free_motion", "action", "holding", "interaction")


def node_label(node_id: str, attrs: Mapping[str, Any]) -> str:
    """`lid` for a plain node, `lock (closed)` for the node of a stateful object's state."""
    state = attrs.get("state")
    if state is not None and attrs.get("object") is not None:
        return f"{attrs['object']} ({state})"
    return str(node_id)


def transition_label(transition: Mapping[str, Any]) -> str:
    """`intend lid` for an intention (it names its target), the trigger otherwise."""
    trigger = str(transition.get("trigger", ""))
    target = transition.get("target")
    if trigger == "intend" and target is not None:
        return f"intend {target}"
    return trigger


def number(value: Any, unit: str = "m") -> str:
    """A length [m] with two decimals, or more when two would round it away; in `unit` (cm,
    mm: the scene's units, named after the number) when it is not metres."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        return str(value)
    if unit != "m":
        from afford.scene.fields import LENGTH_UNITS

        return f"{v * LENGTH_UNITS[unit]:.3g} {unit}"
    for digits in (2, 3):
        s = f"{v:.{digits}f}"
        if abs(float(s) - v) < 1e-9:
            return s
    return f"{v:.4g}"


def constraint_text(constraint: Mapping[str, Any] | None, unit: str = "m") -> str | None:
    """`funnel r=0.10 d=0.40`, `region 0.12×0.12×0.08` (in cm: `funnel r=5 cm d=30 cm`,
    `region 3×4×3 cm`), or None when there is none."""
    if not constraint:
        return None
    kind = constraint.get("type")
    if kind == "funnel":
        return f"funnel r={number(constraint.get('radius'), unit)} d={number(constraint.get('depth'), unit)}"
    if kind == "region":
        size = constraint.get("size") or ()
        if unit == "m":
            return "region " + "×".join(number(s) for s in size)
        return "region " + "×".join(number(s, unit).split()[0] for s in size) + f" {unit}"
    return str(kind)


def state_text(state: Mapping[str, Any], unit: str = "m") -> str | None:
    """What a state's box shows under its name: its fixture (lengths in `unit`, the scene's),
    and for an action that changes its object's state what the object becomes
    (`funnel r=5 cm d=30 cm, drawer becomes open`)."""
    parts = [constraint_text(state.get("constraint"), unit)]
    effect = state.get("effect")
    if isinstance(effect, Mapping) and effect.get("object") is not None:
        parts.append(f"{effect['object']} becomes {effect.get('state')}")
    text = ", ".join(p for p in parts if p)
    return text or None
