"""What one supervisor tick returns."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afford.runtime.events import Event


@dataclass(frozen=True, eq=False)
class StepResult:
    """What one tick gives.

    Attributes:
        state: the state after this tick's event.
        reference: the operator's reference x̄_R [m, base].
        constrained: the constrained reference x̃_R given to the IK [m, base].
        q: the joint command (7,) [rad], the arm's next joint positions.
        ee: the end effector's position at q [m, base].
        intent: the intended target node this tick (source or caller), or None.
        events: the events of this tick, applied or refused (`Event.applied`).
        hold: True when the tick held the last command (bad sample or unsafe IK output).
    """

    state: str
    reference: np.ndarray
    constrained: np.ndarray
    q: np.ndarray
    ee: np.ndarray
    intent: str | None
    events: tuple[Event, ...]
    hold: bool = False
