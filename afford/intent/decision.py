"""What a model's probabilities predict: the most probable object, or nothing on a tie.

A model that cannot tell two objects apart (equal scores; before any motion every model
built on the movement's start gives exactly uniform probabilities) predicts nothing:
an arg-max would pick whichever object happens to be listed first, so a score would
depend on the order the objects were written in. Probabilities within TIE of one
another are equal here: that absorbs the rounding that a different order of the same
objects can cause, and nothing a model could mean.
"""

from __future__ import annotations

import numpy as np

TIE = 1e-9  # probabilities closer than this are equal
NONE = -1  # the index `predicted` gives a row with no prediction


def predicted(probs: np.ndarray) -> np.ndarray:
    """The predicted object's index per row of probabilities (..., n), NONE where the two
    most probable are tied (one object: always that one)."""
    P = np.asarray(probs, dtype=float)
    best = np.argmax(P, axis=-1)
    if P.shape[-1] < 2:
        return best
    top2 = np.partition(P, P.shape[-1] - 2, axis=-1)[..., -2:]
    return np.where(top2[..., 1] - top2[..., 0] <= TIE, NONE, best)


def decide(probs: np.ndarray) -> int | None:
    """The predicted object's index for one row of probabilities, None on a tie."""
    k = int(predicted(probs))
    return None if k == NONE else k


def tied(probs: np.ndarray) -> np.ndarray:
    """Per object: whether another object's probability is within TIE of its own (the
    model cannot tell it from that one)."""
    P = np.asarray(probs, dtype=float)
    if len(P) < 2:
        return np.zeros(len(P), bool)
    order = np.argsort(P, kind="stable")
    close = np.diff(P[order]) <= TIE
    out = np.zeros(len(P), bool)
    out[order[1:]] |= close
    out[order[:-1]] |= close
    return out
