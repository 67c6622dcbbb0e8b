"""Why nothing happens: for the current state, each way out and what it waits for.

`Supervisor.explain()` returns one `Wait` per transition that could leave the current
state (and one for an intention the state does not allow). Each says, in words and in
numbers, what is missing: the intended target's probability against the threshold and the
hold time (from the intention source), a target whose object is in another state, the
gripper open, the end effector outside the capture zone of the grasp point (with the
distance), the dwell at a contact point.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from afford.runtime.supervisor import Supervisor


@dataclass(frozen=True)
class Wait:
    """One way out of the current state: trigger, destination, target node, what it waits for."""

    trigger: str
    dest: str | None
    target: str | None
    waiting_for: str
    blocked: bool = False  # True: cannot happen until something else changes (object state, ...)
    numbers: dict[str, Any] = field(default_factory=dict, compare=False)

    def __str__(self) -> str:
        to = f" -> {self.dest}" if self.dest else ""
        on = f" [{self.target}]" if self.target else ""
        return f"{self.trigger}{on}{to}: {'blocked: ' if self.blocked else ''}{self.waiting_for}"


def _cm(d: float) -> str:
    return f"{d * 100:.1f} cm"


def explain(sup: Supervisor) -> list[Wait]:
    """The Waits of `sup`'s current state, from its last tick."""
    now = sup.snapshot()
    state, c, closed = now.state, now.constraint, now.closed
    info = sup.spec.by_name[state]
    tol = sup.detector.tol
    out: list[Wait] = []
    for tr in sup.spec.transitions:
        if tr.source != state or tr.trigger == "intend":
            continue
        d = float(np.linalg.norm(now.ee - c.goal)) if c is not None else None
        nums = {} if d is None else {"distance": d}
        if tr.trigger == "grasp":
            where = ("the end effector is at the grasp point" if d is None or d <= tol.grasp_tol
                     else f"the end effector is {_cm(d)} from the grasp point, outside its capture zone "
                          f"({_cm(tol.grasp_tol)})")
            grip = "the gripper is closed: open it, then close it" if closed else "the gripper is open"
            out.append(Wait("grasp", tr.dest, info.target, f"the gripper closing within {_cm(tol.grasp_tol)} "
                            f"of the grasp point; {where}; {grip}", numbers={**nums, "capture": tol.grasp_tol}))
        elif tr.trigger == "leave":
            inside = c is not None and c.inside(now.reference)
            out.append(Wait("leave", tr.dest, None, "the reference leaving the fixture; it is "
                            + ("inside" if inside else "outside, not yet away")))
        elif tr.trigger == "release":
            out.append(Wait("release", tr.dest, None, "the gripper opening; it is " + ("closed" if closed else "open")))
        elif tr.trigger == "done" and info.contact:
            at = "" if d is None else f"; the end effector is {_cm(d)} away"
            out.append(Wait("done", tr.dest, info.target, f"the end effector staying within {_cm(tol.goal_tol)} of "
                            f"the slot point for {tol.dwell:.2f} s{at}", numbers={**nums, "dwell": tol.dwell}))
        elif tr.trigger == "done":
            at = "" if d is None else f"; the held object's origin is {_cm(d)} from the goal"
            out.append(Wait("done", tr.dest, info.target, f"the gripper opening (complete within {_cm(tol.goal_tol)} "
                            f"of the goal) or the reference leaving the fixture{at}", numbers=nums))
    allowed = sup.allowed()
    for target, dest in sup.spec.intents[state].items():
        why = sup.world.why_not(target)
        if why is None and sup.spent is not None and sup.spent[0] == target:
            why = (f"{target} was just let go of or pressed: it is offered again once the reference "
                   f"has left its fixture")
        if why is not None:
            out.append(Wait("intend", dest, target, why, blocked=True))
            continue
        said = getattr(sup.intent_source, "explain", None)
        text = said(target, sup.candidates().get(target)) if callable(said) else None
        out.append(Wait("intend", dest, target, text or "the intention source naming it"))
    last = now.intent
    if last is not None and last not in allowed and last != info.target:
        out.append(Wait("intend", None, last, f"{last} is intended but not a target from {state}", blocked=True))
    if info.kind == "free_motion" and allowed:
        out.append(Wait("grasp", None, None, "an intention first: in FREE_MOTION no approach funnel is on, so "
                        "closing the gripper grasps nothing", blocked=True))
    return out
