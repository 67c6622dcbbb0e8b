"""How well a model predicts: accuracy against time since onset, confusion, Wilson intervals.

For each trial the model runs causally over every sample from the trial's start. Its motion
onset is found from the data (velocity.detect_onset; the trials carry no onset label), and
the prediction "with the first s seconds of motion" is the argmax of the probabilities at
the last sample at or before onset + s (the last sample, if the trial ends earlier).

- accuracy_at[s]: over trials, at s = 0.25, 0.5, 1.0 s (and `curve`: every 0.05 s to 1.5 s);
- accuracy: the mean over trials of the fraction of the curve's instants (0 to 1.5 s after
  onset, within the trial) predicted right; confusion: counts over the same instants;
- intervals: 95 % Wilson score intervals with n = the number of trials (for `accuracy`,
  each trial counted as one fractional success, a conservative choice);
- nll_at[s]: mean negative log-probability of the true target, a check of calibration.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from afford.intent.dataset import Trial
from afford.intent.velocity import detect_onset

TIMES = (0.25, 0.5, 1.0)
CURVE = tuple(round(0.05 * k, 2) for k in range(31))  # 0 .. 1.5 s


def wilson(successes: float, n: int, z: float = 1.959964) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion (successes may be fractional)."""
    if n <= 0:
        return (0.0, 1.0)
    p = successes / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (max(0.0, centre - half), min(1.0, centre + half))


def _at(t: np.ndarray, when: float) -> int:
    return max(0, int(np.searchsorted(t, when, side="right")) - 1)


def evaluate(model, trials: Sequence[Trial], progress=None) -> dict:
    """The metrics of the module docstring, as a JSON-ready dict."""
    labels = sorted({n for tr in trials for n in tr.names})
    li = {n: i for i, n in enumerate(labels)}
    conf = np.zeros((len(labels), len(labels)), int)
    hits = np.zeros((len(trials), len(CURVE)))
    nll = np.zeros((len(trials), len(TIMES)))
    true_hits: dict[float, list[Any]] = {s: [] for s in TIMES}
    overall, missing = [], 0
    for i, tr in enumerate(trials):
        P = model.predict_trial(tr)
        onset = detect_onset(tr.t, tr.x)
        if onset is None:
            missing += 1
            onset = float(tr.t[0])
        span = float(tr.t[-1]) - onset
        used = []
        for j, s in enumerate(CURVE):
            k = _at(tr.t, onset + s)
            pred = int(np.argmax(P[k]))
            hits[i, j] = pred == tr.label
            if s <= span + 1e-9:
                used.append(hits[i, j])
                conf[li[tr.target], li[tr.names[pred]]] += 1
        overall.append(float(np.mean(used)) if used else float(hits[i, 0]))
        for j, s in enumerate(TIMES):
            k = _at(tr.t, onset + s)
            nll[i, j] = -math.log(max(float(P[k, tr.label]), 1e-12))
            if "onset" in tr.meta:  # simulated trials know their true onset
                k = _at(tr.t, float(tr.meta["onset"]) + s)
                true_hits[s].append(int(np.argmax(P[k])) == tr.label)
        if progress and i % 50 == 0:
            progress(f"eval {i}/{len(trials)}")
    n = len(trials)
    col = {s: CURVE.index(s) for s in TIMES}
    acc_at = {str(s): float(hits[:, col[s]].mean()) for s in TIMES}
    out = {
        "model": model.kind,
        "trials": n,
        "accuracy": float(np.mean(overall)),
        "accuracy_ci": list(wilson(float(np.sum(overall)), n)),
        "accuracy_at": acc_at,
        "accuracy_at_ci": {str(s): list(wilson(float(hits[:, col[s]].sum()), n)) for s in TIMES},
        "nll_at": {str(s): float(nll[:, j].mean()) for j, s in enumerate(TIMES)},
        "curve": {"t": list(CURVE), "accuracy": hits.mean(axis=0).tolist(),
                  "ci": [list(wilson(float(h), n)) for h in hits.sum(axis=0)]},
        "confusion": {"labels": labels, "matrix": conf.tolist(),
                      "rows": "true target", "columns": "predicted",
                      "counts": "instants every 0.05 s from onset to 1.5 s after"},
        "onset_not_found": missing,
    }
    if all(len(v) == n for v in true_hits.values()) and n:
        out["accuracy_at_true_onset"] = {str(s): float(np.mean(v)) for s, v in true_hits.items()}
    return out


def evaluate_trigger(model, trials: Sequence[Trial], **trigger) -> dict:
    """What the trigger does on each trial: the first target it engages, and when.

    Every object is allowed throughout (free motion); a run stops at the first engagement,
    as the supervisor would then leave free motion. Returns the fractions of trials whose
    first engagement is right, wrong, or absent, and the median and 90th percentile of the
    time from the detected onset to a right engagement [s].
    """
    from afford.intent.source import ClassifierIntent

    right, wrong, none, delays = 0, 0, 0, []
    for tr in trials:
        src = ClassifierIntent(model, **trigger)
        objects = dict(zip(tr.names, tr.objects))
        allowed = frozenset(tr.names)
        hit = None
        for t, x in zip(tr.t, tr.x):
            g = src.update(float(t), x, objects, allowed)
            if g is not None:
                hit = (g, float(t))
                break
        if hit is None:
            none += 1
            continue
        if hit[0] != tr.target:
            wrong += 1
            continue
        right += 1
        onset = detect_onset(tr.t, tr.x)
        delays.append(hit[1] - (onset if onset is not None else float(tr.t[0])))
    n = max(len(trials), 1)
    return {"right": right / n, "wrong": wrong / n, "none": none / n,
            "delay_s": {"median": float(np.median(delays)) if delays else None,
                        "p90": float(np.percentile(delays, 90)) if delays else None}}
