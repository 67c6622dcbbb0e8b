"""Two models on the same trials: which is better, and does it mean anything at this n.

At each horizon every trial is right or wrong for model A and for model B. Only the
discordant trials say which is better: b = A right and B wrong, c = the other way. The
exact McNemar test is the two-sided binomial test of b against b + c trials with p = 1/2
(`p`: the chance of a split at least this uneven if the models were equally good); with
b + c = 0 it is 1. `diff` is A's accuracy minus B's, with a 95 % interval (Newcombe's
method 10 for paired proportions, from Wilson intervals of the two accuracies).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.stats import binomtest

from afford.intent.evaluate import TIMES, TrialScores, wilson

TEST = "exact McNemar: two-sided binomial test of the discordant trials, p = 1/2"


def mcnemar(a: np.ndarray, b: np.ndarray) -> dict:
    """Paired comparison of two right/wrong vectors over the same trials (module docstring)."""
    a, b = np.asarray(a, bool), np.asarray(b, bool)
    n = len(a)
    a_only, b_only = int(np.sum(a & ~b)), int(np.sum(~a & b))
    both, neither = int(np.sum(a & b)), int(np.sum(~a & ~b))
    k = a_only + b_only
    p = 1.0 if k == 0 else float(binomtest(a_only, k, 0.5).pvalue)
    return {"a_only": a_only, "b_only": b_only, "both": both, "neither": neither,
            "diff": (a_only - b_only) / n if n else 0.0, "diff_ci": list(_newcombe(a, b)), "p": p}


def _newcombe(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """95 % interval of mean(a) − mean(b) for paired booleans (Newcombe 1998, method 10)."""
    n = len(a)
    if n == 0:
        return (-1.0, 1.0)
    p1, p2 = float(a.mean()), float(b.mean())
    l1, u1 = wilson(float(a.sum()), n)
    l2, u2 = wilson(float(b.sum()), n)
    r, s_, t_, u_ = (int(np.sum(a & b)), int(np.sum(a & ~b)), int(np.sum(~a & b)), int(np.sum(~a & ~b)))
    den = (r + s_) * (t_ + u_) * (r + t_) * (s_ + u_)
    if den == 0:
        phi = 0.0
    else:
        cross = r * u_ - s_ * t_
        phi = max(abs(cross) - n / 2, 0.0) * (1 if cross >= 0 else -1) / math.sqrt(den)
    d = p1 - p2
    lo = d - math.sqrt(max((p1 - l1) ** 2 - 2 * phi * (p1 - l1) * (u2 - p2) + (u2 - p2) ** 2, 0.0))
    hi = d + math.sqrt(max((u1 - p1) ** 2 - 2 * phi * (u1 - p1) * (p2 - l2) + (p2 - l2) ** 2, 0.0))
    return (max(-1.0, lo), min(1.0, hi))


def compare(a: TrialScores, b: TrialScores) -> dict:
    """Model A against model B at every horizon; both scored on the same trials."""
    if a.seconds.shape[0] != b.seconds.shape[0] or a.fractions != b.fractions:
        raise ValueError("paired comparison needs both models scored on the same trials and fractions")
    return {
        "a": a.model, "b": b.model, "trials": int(a.seconds.shape[0]), "test": TEST,
        "seconds": {str(s): mcnemar(a.seconds[:, j], b.seconds[:, j]) for j, s in enumerate(TIMES)},
        "time": {str(f): mcnemar(a.time[:, j], b.time[:, j]) for j, f in enumerate(a.fractions)},
        "path": {str(f): mcnemar(a.path[:, j], b.path[:, j]) for j, f in enumerate(a.fractions)},
    }

