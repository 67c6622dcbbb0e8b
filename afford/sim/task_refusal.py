"""Why `afford operator` cannot do a step of its task where it comes, in the task's words.

The refusal names the step, the state the supervisor is in and why it entered it, the
steps that state allows, and the supervisor's other ways out of it (from explain()).
"""

from __future__ import annotations

from typing import Any

from afford.errors import InputError


def _obj(node: str | None) -> str:
    return (node or "").partition(".")[0]


def _step_words(sup: Any, dest: str, target: str) -> str:
    return f"{sup.spec.by_name[dest].label} {_obj(target)}"


def _why_entered(sup: Any) -> str:
    """How the supervisor came into its state: the transitions from the state before it."""
    if len(sup.entered) < 2:
        return "the initial state"
    t, state = sup.entered[-1]
    before = sup.entered[-2][1]
    left = sup.spec.by_name[before]
    done = f"{left.label} {_obj(left.target)}"
    said = {"intend": f"the hand stayed in the approach of {_step_words(sup, state, sup.spec.by_name[state].target)}, "
                      "so the intention source named it",
            "grasp": f"{_obj(sup.spec.by_name[state].target or left.target)} was grasped",
            "release": f"{left.object or 'the held object'} was let go of",
            "done": f"{done} was done" if left.contact else f"{done} was done or abandoned",
            "leave": f"the hand left the fixture of {done}"}
    triggers = sorted({tr.trigger for tr in sup.spec.transitions if tr.source == before and tr.dest == state})
    return f"entered at {t:.2f} s from {before}: " + " or ".join(said.get(tr, tr) for tr in triggers)


def possible_steps(sup: Any) -> list[str]:
    """The task steps that can come next, from the supervisor's current state."""
    info = sup.spec.by_name[sup.state]
    steps = []
    if info.target is not None and info.label is not None and sup.constraint is not None:
        steps.append(f"{info.label} {_obj(info.target)}")  # the one under way
    steps += [_step_words(sup, d, t) for t, d in sup.spec.intents[sup.state].items()
              if sup.world.current(t) and not (sup.spent is not None and sup.spent[0] == t)]
    if any(tr.source == sup.state and tr.trigger == "release" for tr in sup.spec.transitions):
        steps.append("release")
    return steps


def refusal(sup: Any, number: int, text: str, node: str) -> InputError:
    """The error for step `number` (`text`) whose target `node` the current state does not offer."""
    why = sup.world.why_not(node)
    steps = possible_steps(sup)
    outs = [f"{w.trigger} -> {w.dest} ({w.waiting_for})" for w in sup.explain()
            if w.trigger != "intend" and w.dest is not None and not w.blocked]
    return InputError(f"--task: step {number} '{text}' is not possible from {sup.state} ({_why_entered(sup)}"
                      + (f"; {why}" if why else "") + "). Steps possible here: " + (", ".join(steps) or "none")
                      + (". The supervisor leaves it on: " + "; ".join(outs) if outs else "") + ".")
