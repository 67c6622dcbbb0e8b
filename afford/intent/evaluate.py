"""How well a model predicts: accuracy against time since onset and at fractions of the
reach, confusion, Wilson intervals, and what the data did not allow.

For each trial the model runs causally over every sample from the trial's start. Its motion
onset and end are found from the data (onset.trial_onset; trials carry no onset label),
and the prediction at a horizon is the most probable object at the **last sample at or
before the horizon** (never a sample after it), or none where the model cannot tell
(decision.predicted: the two most probable tied, as before any motion); no prediction
counts as wrong, and `no_prediction` says at how many trials of each horizon it happened:

- seconds: horizon onset + s, s = 0.25, 0.5, 1.0 (and `curve`: every 0.05 s to 1.5 s). A
  trial that ends before it is scored at its last sample and counted in `short_trials`;
- fractions of the reach, by time: horizon onset + f (end − onset); by path length: the last
  sample whose path length since the onset is at most f × the path length from onset to
  end (path = the integral of the offline smoothed speed, plus, for a trial cut after its
  onset, the estimated path before its first sample). A trial whose end is not found
  (still moving at its last sample) uses its last sample as the end (`end_not_found`);
- a horizon before the first sample (a cut trial with an estimated onset) is scored at the
  first sample and counted in `before_first_sample`;
- onset: how each trial's onset was found (`onset`: detected, first_sample, estimated,
  unknown, none) and `onset_at_first_sample`, the trials whose threshold onset is their
  first sample (first_sample + estimated + unknown);
- accuracy: the mean over trials of the fraction of the curve's instants (0 to 1.5 s after
  onset, within the trial) predicted right; confusion: counts over the same instants
  (an instant without a prediction is in no column: `confusion.no_prediction`, per true
  target, counts those);
- intervals: 95 % Wilson score intervals with n = the number of trials (for `accuracy`,
  each trial counted as one fractional success, a conservative choice);
- nll_at[s]: mean negative log-probability of the true target, a check of calibration.

`score_trials` keeps each trial's right/wrong at every horizon, so that two models can be
compared trial by trial on the same trials (paired.compare).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from afford.intent.dataset import Trial
from afford.intent.decision import NONE, predicted
from afford.intent.onset import TrialOnset, trial_onset
from afford.intent.velocity import smoothed_speed

TIMES = (0.25, 0.5, 1.0)
FRACTIONS = (0.1, 0.25, 0.5, 0.75)
CURVE = tuple(round(0.05 * k, 2) for k in range(31))  # 0 .. 1.5 s
ROUNDING = ("the prediction at a horizon is the one at the last sample at or before it "
            "(by path: the last sample whose path since onset is at most the fraction); a "
            "horizon before the first sample uses the first, one after the last the last")
STATUSES = ("detected", "first_sample", "estimated", "unknown", "none")


def wilson(successes: float, n: int) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion: scipy's for a whole count of successes; a
    fractional count (`accuracy`, above) by the same score formula, as scipy takes whole counts only."""
    from scipy.stats import binomtest, norm

    if n <= 0:
        return (0.0, 1.0)
    if float(successes).is_integer():
        ci = binomtest(int(successes), n).proportion_ci(0.95, method="wilson")
        return (float(ci.low), float(ci.high))
    z = float(norm.ppf(0.975))
    p = successes / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (max(0.0, centre - half), min(1.0, centre + half))


def _at(t: np.ndarray, when: float) -> int:
    return max(0, int(np.searchsorted(t, when, side="right")) - 1)


@dataclass
class Horizons:
    """Which sample scores each horizon of one trial, and what that sample stood for."""

    seconds: list[int]
    time: list[int]
    path: list[int]
    short: list[bool]  # per TIMES: the trial ends before onset + s
    early: dict[str, list[bool]] = field(default_factory=dict)  # horizon before the first sample


def horizons(tr: Trial, on: TrialOnset, fractions: Sequence[float]) -> Horizons:
    """The scoring samples of a trial at TIMES and at the fractions (module docstring)."""
    t = tr.t
    t0, t_last = float(t[0]), float(t[-1])
    sec = [_at(t, on.time + s) for s in TIMES]
    short = [on.time + s > t_last + 1e-9 for s in TIMES]
    end = on.end if on.end is not None else t_last
    span = max(end - on.time, 0.0)
    tim = [_at(t, on.time + f * span) for f in fractions]
    # path since onset: the integral of the offline speed from the first sample, plus the
    # estimated path before it (cut trials); a detected onset starts the count at its sample
    sp = smoothed_speed(t, tr.x)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (sp[1:] + sp[:-1]) * np.diff(t))])
    cum = cum + on.path_before - (float(np.interp(on.time, t, cum)) if on.time > t0 else 0.0)
    total = float(np.interp(end, t, cum))
    pth = [max(0, int(np.searchsorted(cum, f * total, side="right")) - 1) for f in fractions]
    early = {"seconds": [on.time + s < t0 for s in TIMES],
             "time": [on.time + f * span < t0 for f in fractions],
             "path": [f * total < cum[0] for f in fractions]}
    return Horizons(sec, tim, pth, short, early)


@dataclass
class TrialScores:
    """Right (1) or wrong (0) per trial and horizon, for summaries and paired tests."""

    model: str
    fractions: tuple[float, ...]
    seconds: np.ndarray  # (trials, len(TIMES))
    time: np.ndarray  # (trials, len(fractions))
    path: np.ndarray
    curve: np.ndarray  # (trials, len(CURVE))
    overall: np.ndarray  # (trials,)
    nll: np.ndarray  # (trials, len(TIMES))
    true_onset: np.ndarray | None  # (trials, len(TIMES)) when every trial knows its onset
    confusion: np.ndarray
    labels: list[str]
    onsets: list[TrialOnset]
    short: np.ndarray  # (trials, len(TIMES)) bool
    early: dict[str, np.ndarray]
    end_not_found: int
    # per kind of horizon ("seconds", "time", "path", "curve"): no prediction, (trials, horizons)
    undecided: dict[str, np.ndarray] = field(default_factory=dict)
    undecided_by_target: np.ndarray | None = None  # curve instants without a prediction, per label


def score_trials(model, trials: Sequence[Trial], fractions: Sequence[float] = FRACTIONS,
                 progress: Callable[[str], None] | None = None,
                 onsets: Sequence[TrialOnset] | None = None) -> TrialScores:
    """Run the model over every trial and score it at every horizon (module docstring)."""
    fractions = tuple(float(f) for f in fractions)
    labels = sorted({n for tr in trials for n in tr.names})
    li = {n: i for i, n in enumerate(labels)}
    m = len(trials)
    conf = np.zeros((len(labels), len(labels)), int)
    sc = {k: np.zeros((m, n)) for k, n in (("seconds", len(TIMES)), ("time", len(fractions)),
                                             ("path", len(fractions)), ("curve", len(CURVE)),
                                             ("nll", len(TIMES)), ("true", len(TIMES)))}
    overall = np.zeros(m)
    short = np.zeros((m, len(TIMES)), bool)
    early = {k: np.zeros((m, n), bool) for k, n in (("seconds", len(TIMES)), ("time", len(fractions)),
                                                    ("path", len(fractions)))}
    undecided = {k: np.zeros(a.shape, bool) for k, a in sc.items() if k in ("seconds", "time", "path", "curve")}
    no_pred = np.zeros(len(labels), int)
    found: list[TrialOnset] = []
    has_true = bool(trials) and all("onset" in tr.meta for tr in trials)
    for i, tr in enumerate(trials):
        P = model.predict_trial(tr)
        pred = predicted(P)
        right = pred == tr.label
        none = pred == NONE
        on = onsets[i] if onsets is not None else trial_onset(tr.t, tr.x)
        found.append(on)
        h = horizons(tr, on, fractions)
        sc["seconds"][i] = right[h.seconds]
        sc["time"][i] = right[h.time]
        sc["path"][i] = right[h.path]
        for kind in ("seconds", "time", "path"):
            undecided[kind][i] = none[getattr(h, kind)]
        short[i] = h.short
        for kind, flags in early.items():
            flags[i] = h.early[kind]
        span = float(tr.t[-1]) - on.time
        used = []
        for j, s in enumerate(CURVE):
            k = _at(tr.t, on.time + s)
            sc["curve"][i, j] = right[k]
            undecided["curve"][i, j] = none[k]
            if s <= span + 1e-9:
                used.append(right[k])
                if none[k]:
                    no_pred[li[tr.target]] += 1
                else:
                    conf[li[tr.target], li[tr.names[int(pred[k])]]] += 1
        overall[i] = float(np.mean(used)) if used else float(right[_at(tr.t, on.time)])
        for j, k in enumerate(h.seconds):
            sc["nll"][i, j] = -math.log(max(float(P[k, tr.label]), 1e-12))
        if has_true:
            for j, s in enumerate(TIMES):
                sc["true"][i, j] = right[_at(tr.t, float(tr.meta["onset"]) + s)]
        if progress and i % 50 == 0:
            progress(f"eval {i}/{m}")
    return TrialScores(model.kind, fractions, sc["seconds"], sc["time"], sc["path"], sc["curve"],
                       overall, sc["nll"], sc["true"] if has_true else None, conf, labels, found,
                       short, early, sum(on.end is None for on in found), undecided, no_pred)


def _keyed(values, keys) -> dict:
    return {str(k): v for k, v in zip(keys, values)}


def summarise(s: TrialScores) -> dict:
    """The JSON-ready metrics of the module docstring from per-trial scores."""
    n = len(s.overall)

    def acc(a):
        return [float(v) for v in a.mean(axis=0)] if n else [0.0] * a.shape[1]

    def ci(a):
        return [list(wilson(float(v), n)) for v in a.sum(axis=0)]

    status = {k: sum(on.status == k for on in s.onsets) for k in STATUSES}
    out = {
        "model": s.model,
        "trials": n,
        "accuracy": float(np.mean(s.overall)) if n else 0.0,
        "accuracy_ci": list(wilson(float(np.sum(s.overall)), n)),
        "accuracy_at": _keyed(acc(s.seconds), TIMES),
        "accuracy_at_ci": _keyed(ci(s.seconds), TIMES),
        "accuracy_at_fraction": {"time": _keyed(acc(s.time), s.fractions),
                                 "path": _keyed(acc(s.path), s.fractions)},
        "accuracy_at_fraction_ci": {"time": _keyed(ci(s.time), s.fractions),
                                    "path": _keyed(ci(s.path), s.fractions)},
        "rounding": ROUNDING,
        "nll_at": _keyed([float(v) for v in s.nll.mean(axis=0)] if n else [0.0] * len(TIMES), TIMES),
        "curve": {"t": list(CURVE), "accuracy": acc(s.curve), "ci": ci(s.curve),
                  "no_prediction": [int(v) for v in s.undecided["curve"].sum(axis=0)]
                  if "curve" in s.undecided else []},
        "confusion": {"labels": s.labels, "matrix": s.confusion.tolist(),
                      "rows": "true target", "columns": "predicted",
                      "counts": "instants every 0.05 s from onset to 1.5 s after",
                      "no_prediction": [int(v) for v in (s.undecided_by_target if s.undecided_by_target
                                                         is not None else np.zeros(len(s.labels)))]},
        "no_prediction": {k: _keyed([int(v) for v in s.undecided[k].sum(axis=0)],
                                    TIMES if k == "seconds" else s.fractions)
                          for k in ("seconds", "time", "path") if k in s.undecided},
        "short_trials": _keyed([int(v) for v in s.short.sum(axis=0)], TIMES),
        "before_first_sample": {k: _keyed([int(v) for v in a.sum(axis=0)],
                                          TIMES if k == "seconds" else s.fractions)
                                for k, a in s.early.items()},
        "onset": status,
        "onset_at_first_sample": status["first_sample"] + status["estimated"] + status["unknown"],
        "onset_not_found": status["none"],
        "end_not_found": s.end_not_found,
    }
    if s.true_onset is not None:
        out["accuracy_at_true_onset"] = _keyed(acc(s.true_onset), TIMES)
    return out


def evaluate(model, trials: Sequence[Trial], progress=None,
             fractions: Sequence[float] = FRACTIONS) -> dict:
    """The metrics of the module docstring, as a JSON-ready dict."""
    return summarise(score_trials(model, trials, fractions, progress))


def evaluate_trigger(model, trials: Sequence[Trial], **trigger) -> dict:
    """What the trigger does on each trial: the first target it engages, and when.

    Every object is allowed throughout (free motion); a run stops at the first engagement,
    as the supervisor would then leave free motion. Returns the fractions of trials whose
    first engagement is right, wrong, or absent, and the median and 90th percentile of the
    time from the detected onset to a right engagement [s].
    """
    from afford.intent.classifier_source import ClassifierIntent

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
        delays.append(hit[1] - trial_onset(tr.t, tr.x).time)
    n = max(len(trials), 1)
    return {"right": right / n, "wrong": wrong / n, "none": none / n,
            "delay_s": {"median": float(np.median(delays)) if delays else None,
                        "p90": float(np.percentile(delays, 90)) if delays else None}}
