"""From probabilities to an intention: the FSM filter, a threshold with hysteresis, a hold.

Each tick the trigger gets the probabilities over the scene's objects and the targets the
current state allows. Only an allowed target can be returned (the FSM filter). Probabilities
are not renormalised over the allowed targets: when the hand heads for a disallowed object,
an allowed neighbour must not inherit its mass and lock a fixture.

- Engage: the best allowed target has p ≥ `on` continuously for `hold` seconds (and, when
  the caller says which targets the hand is approaching, is one of them: a classifier
  trained on reaches says little sensible about a hand that retreats from everything).
  Never on a tie: a target whose p another object's equals (decision.tied) is no
  candidate, whatever the threshold, since the model cannot tell the two apart.
- Release: the engaged target's p falls below `off` (< on: hysteresis), or it is no longer
  allowed. While engaged the trigger returns that target (when allowed), None otherwise.
- Recovery: a target that was engaged and then stopped being allowed (the supervisor took
  it: ACTION(X)) and is allowed again (the operator left the funnel) is blocked until its p
  falls below `off` or `refractory` seconds pass, so the same wrong guess does not
  immediately lock the fixture again; other targets may engage at once.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from afford.intent.decision import tied as tied_probs


@dataclass(frozen=True)
class TriggerParams:
    """Thresholds [probability] and times [s]."""

    on: float = 0.8
    off: float = 0.5
    hold: float = 0.15
    refractory: float = 1.0

    def __post_init__(self):
        if not 0.0 <= self.off <= self.on <= 1.0:
            raise ValueError("need 0 <= off <= on <= 1")
        if self.hold < 0 or self.refractory < 0:
            raise ValueError("hold and refractory must be >= 0")


class Trigger:
    """Stateful; `reset` between runs."""

    def __init__(self, params: TriggerParams | None = None):
        self.p = params or TriggerParams()
        self.reset()

    def reset(self) -> None:
        self.engaged: str | None = None
        self._cand: str | None = None
        self._cand_since = 0.0
        self._taken: set[str] = set()  # engaged, then disallowed (the FSM took it)
        self._blocked: dict[str, float] = {}  # target -> time it was blocked

    def update(self, t: float, probs: Mapping[str, float], allowed: frozenset[str],
               approaching: frozenset[str] | None = None,
               tied: frozenset[str] | None = None) -> str | None:
        """One tick: time [s], probability per object name, allowed target names,
        (optionally) the targets the hand is approaching: only those may engage, and the
        names the model cannot tell from another object (None: those whose probability
        another name's equals; a caller whose names share an object's probability says
        which): none of them may engage."""
        p = self.p
        if tied is None:
            names = list(probs)
            flags = tied_probs(np.fromiter((probs[g] for g in names), float, len(names)))
            tied = frozenset(g for g, f in zip(names, flags) if f)
        for g in list(self._taken):
            if g in allowed:  # back where g can be intended: the operator left g's funnel
                self._taken.discard(g)
                self._blocked[g] = t
        for g, since in list(self._blocked.items()):
            if probs.get(g, 0.0) < p.off or t - since >= p.refractory:
                del self._blocked[g]
        if self.engaged is not None:
            g = self.engaged
            if g not in allowed:
                self._taken.add(g)
                self.engaged = None
            elif probs.get(g, 0.0) < p.off:
                self.engaged = None
        best, best_p = None, -1.0
        for g in sorted(allowed):  # sorted: ties break the same way every run
            q = probs.get(g, 0.0)
            if q > best_p and g not in self._blocked and (approaching is None or g in approaching):
                best, best_p = g, q
        if best is None or best_p < p.on or best in tied:
            self._cand = None
        elif best != self._cand:
            self._cand, self._cand_since = best, t
        if (self._cand is not None and self._cand != self.engaged
                and t - self._cand_since >= p.hold - 1e-9):
            self.engaged = self._cand
        if self.engaged is not None and self.engaged in allowed:
            return self.engaged
        return None
