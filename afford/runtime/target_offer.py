"""The targets an intention may name from a state, and the fixture intending each switches on.

A state's targets (the spec's `intents`) are offered when their objects are in the right
state (afford.runtime.world_state), except the node just let go of or pressed ("spent"):
that one comes back once the hand has left its fixture, so there is no press loop and no
re-grasp on letting go. Both answers are cached (they are asked every tick).
"""

from __future__ import annotations

from collections import ChainMap
from collections.abc import Callable, Mapping, MutableMapping
from typing import cast

import numpy as np

from afford.constraints import Constraint
from afford.runtime.world_state import ObjectStates


class TargetOffer:
    """Offered targets per state, given the object states and the fixtures as placed now.

    Args:
        intents: state -> {target node -> destination state} (SupervisorSpec.intents).
        world: the current object states.
        fixture: destination state -> its fixture as it would apply now, or None.
    """

    def __init__(self, intents: Mapping[str, Mapping[str, str]], world: ObjectStates,
                 fixture: Callable[[str], Constraint | None]):
        self.intents = intents
        self.targets: dict[str, frozenset[str]] = {n: frozenset(v) for n, v in intents.items()}
        self.world = world
        self.fixture = fixture
        self.reset()

    def reset(self) -> None:
        self.spent: str | None = None  # the node just let go of or pressed, until the hand leaves it
        self._allowed_now: tuple[str, int, str | None, frozenset[str]] | None = None
        self._candidates: dict[str, Constraint] | None = None
        self._goals: tuple[frozenset[str], ChainMap[str, np.ndarray]] | None = None

    def changed(self) -> None:
        """The fixtures or object states changed: candidates are computed again."""
        self._candidates = None
        self._goals = None

    def goals(self, state: str, origins: Mapping[str, np.ndarray]) -> Mapping[str, np.ndarray]:
        """Node -> where the hand would go for it: an offered node's slot (the funnel's point, the
        region's centre, as placed now), any other at its object's origin (`origins`), so that a
        hand heading for a node not offered is still seen, and said to be refused."""
        allowed = self.allowed(state)
        if self._goals is None or self._goals[0] != allowed:
            fixtures = self.candidates(state)
            # over the live origins (a held or put-down object moves between ticks)
            live = cast("MutableMapping[str, np.ndarray]", origins)  # only read: ChainMap writes to its first map
            self._goals = (allowed, ChainMap({n: fixtures[n].goal for n in allowed if n in fixtures}, live))
        return self._goals[1]

    def allowed(self, state: str) -> frozenset[str]:
        """Target nodes an intention may name now: the state's, whose objects are in their state."""
        key = self._allowed_now
        if key is None or key[0] != state or key[1] != self.world.version or key[2] != self.spent:
            now = self.world.only_current(self.targets[state]) - {self.spent}
            key = (state, self.world.version, self.spent, now)
            self._allowed_now = key
        return key[3]

    def spent_fixture(self, state: str) -> tuple[str, Constraint] | None:
        """The spent node and its fixture from `state`, or None."""
        dest = self.intents[state].get(self.spent) if self.spent else None
        c = self.fixture(dest) if dest is not None else None
        return None if c is None or self.spent is None else (self.spent, c)

    def forget_spent(self, state: str, x: np.ndarray) -> None:
        """Offer the spent node again once the reference `x` has left its fixture."""
        if self.spent is None:
            return
        spent = self.spent_fixture(state)
        if spent is None or spent[1].left(x):
            self.spent = None

    def candidates(self, state: str) -> Mapping[str, Constraint]:
        """Target node -> the fixture that intending it would switch on, from `state`."""
        if self._candidates is None:
            self._candidates = {}
            for target, dest in self.intents[state].items():
                if not self.world.current(target):
                    continue
                c = self.fixture(dest)
                if c is not None:
                    self._candidates[target] = c
        return self._candidates
