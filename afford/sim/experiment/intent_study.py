"""The paper's intention study: 45 reaches (3 objects × 3 positions × 5), 1 s segments,
the paper's network and the project's default model, each by 5-fold cross-validation.

Reaches come from the simulated operator (`plan_reach`, `observe`) in the
kitchen scene: each object in turn at its scene position and at two others 8.5 cm away
(the paper moved "each object in three different positions"), the other two where the scene
puts them, from the gripper's rest. Each trial goes on `hold` seconds past the reach's end
(the operator then grasps: the closed-loop part shows that takes about a second), so its
first part holds one to three whole seconds of motion and grasp.

Segments: the whole 1 s windows [onset + k, onset + k + 1] (k = 0, 1, ...) within the trial,
the onset found from the data (`afford.intent.velocity.detect_onset`); each is classified
by the model's prediction at its end (the paper's network sees exactly that last second).
Folds: fold f holds out the f-th repetition of every (object, position) cell, so every fold
has every cell once and a trial is never in its own training set.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Callable

import numpy as np

from afford.intent.dataset import Trial
from afford.intent.decision import decide
from afford.intent.evaluate import wilson
from afford.intent.models import make_model
from afford.intent.operator import OperatorParams, observe, plan_reach
from afford.intent.velocity import detect_onset

OFFSETS = ((0.0, 0.0, 0.0), (-0.06, 0.06, 0.0), (0.06, -0.06, 0.0))  # [m] the 3 positions
REPEATS = 5
FOLDS = 5
HOLD = (1.0, 1.5)  # [s] after the reach: the grasp (see the module docstring)
MODELS = ("paper", "default")


def study_trials(names, positions, rest, seed: int, op: OperatorParams | None = None) -> list[Trial]:
    """3 objects × 3 positions × 5 reaches; trial.meta has its cell and repetition."""
    op = replace(op or OperatorParams(), hold=HOLD)
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), 45]))
    base = np.asarray(positions, float)
    out = []
    for i, name in enumerate(names):
        for j, off in enumerate(OFFSETS):
            objs = base.copy()
            objs[i] = base[i] + np.asarray(off)
            for r in range(REPEATS):
                start = np.asarray(rest, float) + rng.normal(0.0, 0.01, 3)
                goal = objs[i] + np.array([0.0, 0.0, rng.uniform(*op.approach_height)])
                goal = goal + rng.normal(0.0, op.endpoint, 3)
                reach = plan_reach(rng, start, goal, op)
                t, x, info = observe(rng, reach, op)
                meta = {"object": i, "position": j, "repeat": r,
                        "onset": round(reach.onset + info["latency"], 4)}
                out.append(Trial(name, tuple(names), objs.copy(), t, x, meta))
    return out


def segment_ends(tr: Trial) -> list[float]:
    """End times [s] of the trial's whole 1 s segments from the detected onset."""
    onset = detect_onset(tr.t, tr.x)
    if onset is None:
        onset = float(tr.t[0])
    ends, k = [], 1
    while onset + k <= float(tr.t[-1]) + 1e-9:
        ends.append(onset + k)
        k += 1
    return ends


def _classify(model, tr: Trial, ends: list[float]) -> list[int | None]:
    """The prediction at each segment's end (None where the model cannot tell)."""
    P = model.predict_trial(tr)
    idx = [max(0, int(np.searchsorted(tr.t, e, side="right")) - 1) for e in ends]
    return [decide(P[k]) for k in idx]


def cross_validate(trials: list[Trial], kind: str, seed: int = 0,
                   progress: Callable[[], None] | None = None, folds: int = FOLDS) -> dict:
    """Segment-level accuracy, Wilson interval and confusion of `kind` by 5-fold CV."""
    labels = sorted(trials[0].names)
    li = {n: i for i, n in enumerate(labels)}
    conf = np.zeros((len(labels), len(labels)), int)
    per_trial = []
    segments = undecided = 0
    for f in range(folds):
        train = [tr for tr in trials if tr.meta["repeat"] % folds != f]
        test = [tr for tr in trials if tr.meta["repeat"] % folds == f]
        model = make_model(kind).fit(train, seed=seed)
        for tr in test:
            ends = segment_ends(tr)
            preds = _classify(model, tr, ends)
            per_trial.append(sum(p is not None and tr.names[p] == tr.target for p in preds))
            segments += len(preds)
            for p in preds:
                if p is None:  # counted wrong: in the segments, in no column
                    undecided += 1
                else:
                    conf[li[tr.target], li[tr.names[p]]] += 1
        if progress:
            progress()
    n = segments
    hits = int(np.trace(conf))
    return {"model": kind, "segments": n, "correct": hits, "no_prediction": undecided,
            "accuracy": hits / n if n else 0.0, "accuracy_ci": list(wilson(hits, n)),
            "confusion": {"labels": labels, "matrix": conf.tolist(),
                          "rows": "true target", "columns": "predicted"}}


def train_all(trials: list[Trial], seed: int = 0) -> dict:
    """Each model trained on all 45 trials: what the closed loop's classifier conditions use."""
    return {k: make_model(k).fit(trials, seed=seed) for k in MODELS}


def run_study(trials: list[Trial], seed: int, progress=None, folds: int = FOLDS) -> dict:
    """Both models on the same trials, the paper's network first (`folds` folds each)."""
    results = {k: cross_validate(trials, k, seed, progress, folds) for k in MODELS}
    seg = [len(segment_ends(tr)) for tr in trials]
    return {"trajectories": len(trials), "segments": int(sum(seg)), "folds": folds,
            "segments_per_trajectory": {str(k): seg.count(k) for k in sorted(set(seg))},
            "models": results}
