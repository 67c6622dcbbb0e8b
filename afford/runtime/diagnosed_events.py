"""Events that change nothing but say why nothing happens (`applied=False`), for the operator.

A grasp in FREE_MOTION (nothing intended, so no capture zone is on) and a classifier sure of a
target the state does not offer: without these the operator sees the arm ignore them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from afford.constraints import Constraint
from afford.runtime.events import Event


def grasp_nothing(state: str, ee: np.ndarray, grasp_points: Mapping[str, Constraint]) -> Event:
    """The gripper closed in FREE_MOTION `state`; `grasp_points`: target -> its approach fixture."""
    best, best_d = None, math.inf
    for target, c in grasp_points.items():
        d = float(np.linalg.norm(ee - c.goal))
        if d < best_d:
            best, best_d = target, d
    near = f"; the nearest grasp point, of {best}, is {best_d * 100:.1f} cm away" if best else ""
    return Event("grasp", best, f"closed in {state}: no object is intended, so no capture zone "
                                f"is active{near}", applied=False)


class UnofferedWish:
    """A classifier confident about a target this state does not offer: said once per episode.

    Sources with probabilities (`probs`, `trigger.p.on`: ClassifierIntent) only; the trigger
    never returns such a target (the FSM filter), so without this event the operator sees
    nothing happen and cannot tell why. An episode ends when no target is sure, or a sure one
    is offered.
    """

    def __init__(self) -> None:
        self.reported: str | None = None  # the last unoffered target reported

    def reset(self) -> None:
        self.reported = None

    def check(self, source: Any, allowed: frozenset[str], state: str, target_now: str | None,
              why_not: Callable[[str], str | None]) -> Event | None:
        """The event to report now, if any.

        Args:
            source: the intention source (read: `probs`, `trigger.p.on`).
            allowed: the targets offered now.
            state: the current state; `target_now`: its own target (never reported).
            why_not: a target -> why the state does not offer it, or None (asked only when needed).
        """
        probs = getattr(source, "probs", None)
        trig = getattr(source, "trigger", None)
        if not probs or trig is None:
            return None
        on = trig.p.on
        sure = [n for n, p in probs.items() if p >= on]
        if not sure or any(n in allowed for n in sure):
            self.reported = None
            return None
        node = max(sure, key=lambda n: (probs[n], n))
        if node == self.reported or node == target_now:
            return None
        self.reported = node
        why = why_not(node)
        return Event("intend", node, f"p({node}) = {probs[node]:.2f} >= {on:.2f}, but "
                     + (why or f"{node} is not a target from {state}"), applied=False)
