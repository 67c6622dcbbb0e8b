"""Prequential scoring (`afford intent eval --online`): each trial predicted, then learned from.

The trials go in session order (by `meta.session` and `meta.start` when every trial has a
`start`, as `--reaches` writes them; else in file order). Trial k is predicted by a model
of kind `learn` trained on trials 0..k-1, retrained every `every` trials; until the first
training succeeds (too few trials, one group for the cross-validation to hold out) the
starting model predicts. So a score says what a model learning in the session would have
done, never having seen the trial it predicts.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from afford.intent.dataset import Trial
from afford.intent.models import make_model
from afford.intent.models.model_base import IntentModel


def session_order(trials: Sequence[Trial]) -> list[Trial]:
    """The trials as their session went: by (session, start) when each has a start, else as given."""
    if trials and all(isinstance(tr.meta.get("start"), (int, float)) for tr in trials):
        return sorted(trials, key=lambda tr: (str(tr.meta.get("session", "")), float(tr.meta["start"])))
    return list(trials)


class Prequential:
    """Stands for a model in `score_trials`: predicts each trial with what was learned before it.

    `score_trials` asks for the trials' predictions in order, once each; this object learns
    from each trial right after predicting it.
    """

    def __init__(self, start: IntentModel, learn: str, every: int = 10, seed: int = 0):
        self.kind = f"{start.kind}, learning {learn} online"
        self.current, self.learn, self.every, self.seed = start, learn, max(1, int(every)), seed
        self.seen: list[Trial] = []
        self.retrained = 0  # trainings that succeeded
        self.refused = 0  # trainings the data did not allow (too few trials or groups)

    def predict_trial(self, trial: Trial) -> np.ndarray:
        P = self.current.predict_trial(trial)
        self.seen.append(trial)
        if len(self.seen) % self.every == 0:
            try:
                self.current = make_model(self.learn).fit(self.seen, seed=self.seed)
                self.retrained += 1
            except ValueError:
                self.refused += 1
        return P
