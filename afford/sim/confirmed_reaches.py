"""The reaches a session's supervisor confirmed, kept as intention trials (labels for free).

A reach starts when a free state is entered (FREE_MOTION, FREE_MOTION(X)) and is the hand's
reference from then until the supervisor enters the ACTION or INTERACTION it led to. It is
kept, labelled with that state's target, only once the state confirms it: a grasp applied in
ACTION(X), or `done` complete (a contact action done, an interaction done). A reach that
ends in `leave` or an abandoned state is dropped, as is one whose free state offers fewer than
two nodes (nothing to choose between). Each trial is the dataset format of `afford intent`
(INTERFACES.md "Datasets"): the nodes the free state offers (the one just let go of too), at
their objects' positions when the reach began, with their slots' goals (the funnel's point,
the region's centre), as the run time's intention sees them.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from afford.intent.dataset import Trial, write_dataset

FREE = ("free_motion", "holding")
MIN_SAMPLES = 3  # a reach shorter than this many ticks is no motion to learn from
MAX_TRIALS = 100_000  # a session's kept reaches, at most


class ConfirmedReaches:
    """Collects the confirmed reaches of one session, tick by tick (`tick`), then `write`s them."""

    def __init__(self) -> None:
        self.trials: list[Trial] = []
        self._state: str | None = None  # the state after the last tick
        self._t: list[float] = []
        self._x: list[Sequence[float]] = []
        self._offered: dict[str, np.ndarray] = {}  # node -> its object's position
        self._goals: dict[str, np.ndarray] = {}  # node -> where its slot asks the hand to go
        self._pending: tuple[str, Trial] | None = None  # (state, its reach) awaiting confirmation

    def tick(self, sup: Any, t: float, r: Any) -> None:
        """After each Supervisor.step (at `t`, its StepResult `r`), in order."""
        pending = self._pending
        if pending is not None and self._state == pending[0]:  # this tick began in the awaited state
            for ev in r.events:
                if ev.applied and (ev.trigger == "grasp" or (ev.trigger == "done" and ev.reason == "complete")):
                    if len(self.trials) < MAX_TRIALS:
                        self.trials.append(pending[1])
                    self._pending = None
                    break
        if r.state != self._state:
            self._state = r.state
            self._entered(sup, r.state)
        if sup.spec.kind_of(r.state) in FREE:
            x = r.reference
            self._t.append(float(t))
            self._x.append((float(x[0]), float(x[1]), float(x[2])))

    def _entered(self, sup: Any, state: str) -> None:
        spec = sup.spec
        kind = spec.kind_of(state)
        if kind in FREE:
            # every node the state offers, the one just let go of too: it is one of the choices
            self._pending = None
            self._t, self._x = [], []
            self._offered = {n: np.array(sup.objects[n], dtype=float) for n in spec.intents[state] if n in sup.objects}
            fixtures = sup.candidates()
            self._goals = {n: np.array(fixtures[n].goal, dtype=float) if n in fixtures else p
                           for n, p in self._offered.items()}
            return
        target = spec.target_of(state)
        if kind in ("action", "interaction") and target in self._offered and len(self._offered) >= 2 \
                and len(self._t) >= MIN_SAMPLES:
            names = tuple(sorted(self._offered))
            trial = Trial(target=target, names=names, objects=np.array([self._goals[n] for n in names]),
                          t=np.array(self._t) - self._t[0], x=np.array(self._x),
                          meta={"source": "confirmed", "scene": spec.scene, "start": round(self._t[0], 6)},
                          origins=np.array([self._offered[n] for n in names]))
            self._pending = (state, trial)
        else:
            self._pending = None

    def following(self, sup: Any, then: Callable[[Any, float, float], None] | None = None
                  ) -> Callable[[Any, float, float], None]:
        """A live loop's `on_tick` hook (StepResult, t, gripper): keeps the reaches, then calls `then`."""
        def tick(r: Any, t: float, gripper: float) -> None:
            self.tick(sup, t, r)
            if then is not None:
                then(r, t, gripper)
        return tick

    def write(self, folder: str | Path) -> str:
        """The kept reaches as a dataset folder (replaced whole, as `afford intent import` does);
        returns what was written, in words: `N confirmed (their targets)`."""
        write_dataset(folder, self.trials)
        return f"{len(self.trials)} confirmed ({', '.join(t.target for t in self.trials) or 'none'})"
