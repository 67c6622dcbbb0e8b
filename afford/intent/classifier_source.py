"""`ClassifierIntent`: the run-time IntentSource built from a classifier and the trigger.

Implements afford.runtime.geometric_intent.IntentSource: `update(t, position, objects, allowed)` is
called once per tick whatever the state; it feeds the hand position to the model's
predictor, gets probabilities over the objects, and passes them through the trigger (FSM
filter, threshold with hysteresis, hold, recovery), telling it which targets the hand is
approaching (distance falling faster than APPROACH_SPEED, or within NEAR): only those
may engage, so lifting away from everything after a release engages nothing.

Samples closer together than 1 / `max_rate` (default 30 Hz, the Kinect's rate) are not fed to
the model: at the supervisor's 100 Hz the in-between samples are interpolated from the
tracker's, and feeding them as measurements would make the hand filter over-confident. The
last decision is then returned (if the state still allows it), which keeps the per-tick cost
of those ticks at a few µs.

Graph nodes of one stateful object (a lock closed, a lock open) share a position: the model
sees each distinct position once, and every node there gets that position's probability.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from afford.intent.decision import tied
from afford.intent.features import eq5
from afford.intent.models import load_model, shipped_model
from afford.intent.models.model_base import IntentModel
from afford.intent.trigger import Trigger, TriggerParams

SAME_PLACE = 1e-3  # [m] nodes closer than this are one place for the model
APPROACH_SPEED = 0.03  # [m/s] a target may engage only while the hand nears it this fast ...
NEAR = 0.06  # [m] ... or is already this close to it


class ClassifierIntent:
    """An IntentSource driven by an intention classifier.

    Args:
        model: an IntentModel, a model file's path, or None for the shipped default model.
        threshold: probability at which a target engages [0-1].
        release: probability below which an engaged target releases (< threshold).
        hold: time the target must stay above threshold before it engages [s].
        refractory: how long a target whose funnel was left stays blocked, at most [s].
        max_rate: at most this many samples per second reach the model [Hz]; None: all.
    """

    def __init__(self, model: IntentModel | str | None = None, threshold: float = 0.8,
                 release: float = 0.5, hold: float = 0.15, refractory: float = 1.0,
                 max_rate: float | None = 30.0):
        if model is None:
            model = shipped_model()
        elif not isinstance(model, IntentModel):
            model = load_model(model)
        self.model = model
        self.trigger = Trigger(TriggerParams(threshold, release, hold, refractory))
        self._min_dt = 0.0 if not max_rate else 1.0 / float(max_rate)
        self.reset()

    def reset(self) -> None:
        self.trigger.reset()
        self._key: tuple | None = None
        self._pred: Any = None  # the model's Predictor for the current object set
        self._places_cache: Any = None
        self._last = None  # the predictor's last answer, and the approach set computed with it
        self._approaching: frozenset[str] = frozenset()
        self._tied: frozenset[str] = frozenset()  # nodes whose place the model cannot tell from another
        self.probs: dict[str, float] = {}  # the last probabilities, per node (for logs)
        self._t_in: float | None = None  # time of the last sample fed to the model
        self._decision: str | None = None

    def _places(self, objects: Mapping[str, np.ndarray]):
        """(owner names, positions (k, 3), node -> place index), cached while nothing moves."""
        names = tuple(sorted(objects))
        pts = np.array([objects[n] for n in names], dtype=float).reshape(-1, 3)
        raw = pts.tobytes()  # comparing bytes is several µs cheaper per tick than array_equal
        if self._places_cache is not None:
            c_names, c_raw, result = self._places_cache
            if c_names == names and c_raw == raw:
                return result
        diff = pts[:, None, :] - pts[None, :, :]
        close = np.einsum("ijk,ijk->ij", diff, diff) < SAME_PLACE ** 2
        first = np.argmax(close, axis=1)  # the first node at each node's place
        owners = sorted(set(first.tolist()))
        index = {o: i for i, o in enumerate(owners)}
        group = {n: index[int(first[i])] for i, n in enumerate(names)}
        result = ([names[o] for o in owners], pts[owners], group)
        self._places_cache = (names, raw, result)
        return result

    def update(self, t: float, position, objects: Mapping[str, np.ndarray],
               allowed: frozenset[str]) -> str | None:
        t_in = self._t_in
        if t_in is not None and t_in <= t < t_in + self._min_dt - 1e-9:  # between tracker samples
            return self._decision if self._decision in allowed else None
        self._t_in = t
        self._decision = self._update(t, position, objects, allowed)
        return self._decision

    def explain(self, target: str, constraint=None) -> str:
        """What intending `target` waits for: its probability against the threshold and hold."""
        p = self.trigger.p
        q = self.probs.get(target)
        if q is None:
            return f"the classifier has given no probability for {target} yet (threshold {p.on:.2f})"
        parts = [f"p({target}) = {q:.2f} against the threshold {p.on:.2f}, held for {p.hold:.2f} s"]
        if target not in self._approaching:
            parts.append("the hand is not approaching it")
        if target in self._tied:
            parts.append("the classifier cannot tell it from another object (equal probabilities)")
        if self.trigger.engaged not in (None, target):
            parts.append(f"{self.trigger.engaged} is engaged")
        return "; ".join(parts)

    def _update(self, t: float, position, objects: Mapping[str, np.ndarray],
                allowed: frozenset[str]) -> str | None:
        if not objects:
            return self.trigger.update(t, {}, frozenset())
        owner, pts, group = self._places(objects)
        key = tuple(owner)
        if key != self._key:
            keep = self._pred is not None and self.model.kind != "paper"
            if not keep:
                self._pred = self.model.predictor(owner)
            self._key = key
        probs = self._pred.update(float(t), np.asarray(position, dtype=float), pts)
        if probs is not self._last:  # the model was re-evaluated (at most 30 Hz)
            self._last = probs
            self.probs = {n: float(probs[group[n]]) for n in group}
            d, ddot, _ = eq5(self._pred.kin.pos, self._pred.kin.vel, pts)
            near = (ddot < -APPROACH_SPEED) | (d < NEAR)
            self._approaching = frozenset(n for n in group if near[group[n]])
            tie = tied(probs)  # between places: nodes of one place share its probability
            self._tied = frozenset(n for n in group if tie[group[n]])
        return self.trigger.update(t, self.probs, frozenset(a for a in allowed if a in objects),
                                   self._approaching, self._tied)
