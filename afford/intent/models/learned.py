"""`learned`: `mincost` plus what a dataset's operators teach, shrunk by grouped cross-validation.

Per object i the score is

    s_i = −β · excess(G_i) + λ · g · Σ_k w_k f_ik / sd_k,    G_i = object_i + δ

with excess and f the features of features_goal at the goals G (where the hand stops: δ,
one offset in the base frame, or none) and g = (L/R) / (L/R + GATE) (at the start of a
movement the minimum-cost answer speaks alone). Without the offset and with λ = 0 the
model is `mincost` with β₀, its own maximum-likelihood rationality: the run time then
computes exactly mincost's probabilities, at mincost's cost.

Training, on scoring steps at TRAIN_RATE over each reach's motion (onset − 0.1 s to
the end of the motion + END_AFTER, at most + 2 s; onset.trial_onset): β₀ by maximum
likelihood; (β₁, δ) by maximum likelihood of the offset minimum-cost predictor; w by
L2-penalised conditional logit with that predictor's logit as offset (convex). Which of
CANDIDATES (no offset and λ = 0: mincost; the offset alone; the offset and λ > 0) is kept
is chosen by cross-validation over the trials' groups (`meta.operator`, else
`meta.session`, else the layout: the objects' placement), whole groups held out: the
held-out log loss per group of each candidate, and the first candidate within one
standard error (over the groups) of the best (the one-standard-error rule: doubt
favours the simpler). With fewer than two groups nothing can be validated: mincost.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy.optimize import minimize, minimize_scalar

from afford.intent.features_goal import GATE, LEARNED_FEATURES, goal_excess, goal_features, step_scores
from afford.intent.models.mincost import excess as mincost_excess
from afford.intent.models.model_base import IntentModel, Predictor, check_array, softmax
from afford.intent.onset import trial_onset

# (the stop offset used, λ), simplest first: what the cross-validation chooses from
CANDIDATES = ((False, 0.0), (True, 0.0), (True, 0.25), (True, 0.5), (True, 0.75), (True, 1.0))
END_AFTER = 0.25  # [s] after the end of the motion: the last steps that teach
FOLDS = 5  # at most; fewer groups: leave one group out
TRAIN_RATE = 15.0  # [Hz] scoring steps that teach
L2 = 1e-6  # on the standardised weights
MAX_OFFSET = 0.5  # [m] per axis, the largest stop offset δ fitted or loaded
NF = len(LEARNED_FEATURES)
MAX_FLOAT_OBJECTS = 32  # up to this many objects a step is scored in plain floats (features_goal.step_scores)


class _Steps:
    """The scoring steps of trials with n objects: hand state, goals' objects, label, group."""

    def __init__(self, p, v, S, L, objs, y, group):
        self.p, self.v, self.S, self.L, self.objs = p, v, S, L, objs
        self.y, self.group = y, group

    def take(self, mask: np.ndarray) -> _Steps:
        return _Steps(self.p[mask], self.v[mask], self.S[mask], self.L[mask], self.objs[mask],
                      self.y[mask], self.group[mask])


class _Recorder(Predictor):
    score_rate = TRAIN_RATE

    def _reset_state(self):
        self.rows: list[tuple[float, list, list, np.ndarray, float]] = []

    def _score(self, t, dt, objects):
        k = self.kin
        self.rows.append((t, list(k.filter.pos), list(k.filter.vel), k.start.copy(), k.path))
        return np.full(len(objects), 1.0 / len(objects))


def trial_groups(trials: Sequence) -> tuple[str, list[int]]:
    """(what the groups are, a group index per trial): operators, sessions, or layouts."""
    for key in ("operator", "session"):
        if trials and all(key in tr.meta for tr in trials):
            names: dict[str, int] = {}
            return key, [names.setdefault(str(tr.meta[key]), len(names)) for tr in trials]
    places: dict[bytes, int] = {}
    return "layout", [places.setdefault(np.round(tr.objects, 4).tobytes(), len(places)) for tr in trials]


def record(trials: Sequence, groups: Sequence[int], filter_params) -> list[_Steps]:
    """The training steps of every trial, one _Steps per object count."""
    blocks: dict[int, list] = {}
    for tr, g in zip(trials, groups):
        on = trial_onset(tr.t, tr.x)
        if on.status == "none":
            continue
        rec = _Recorder(filter_params)
        for t, x in zip(tr.t, tr.x):
            rec.update(float(t), x, tr.objects)
        last = min(on.time + 2.0, on.end + END_AFTER) if on.end is not None else on.time + 2.0
        rows = [r for r in rec.rows if on.time - 0.1 <= r[0] <= last]
        if rows:
            blocks.setdefault(len(tr.names), []).append((rows, tr.objects, tr.label, g))
    out = []
    for items in blocks.values():
        cols: list[list] = [[], [], [], [], [], [], []]
        for rows, objects, label, g in items:
            for _, p, v, S, L in rows:
                for c, val in zip(cols, (p, v, S, L, objects, label, g)):
                    c.append(val)
        out.append(_Steps(*(np.array(c, dtype=float if i < 5 else int) for i, c in enumerate(cols))))
    return out


def _nll(z: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Per-row negative log-likelihood of labels y under logits z (m, n)."""
    z = z - z.max(axis=1, keepdims=True)
    return np.log(np.exp(z).sum(axis=1)) - z[np.arange(len(y)), y]


class LearnedModel(IntentModel):
    kind = "learned"

    def __init__(self, filter_params=None):
        super().__init__(filter_params)
        self.beta0 = self.beta1 = 20.0
        self.offset = np.zeros(3)
        self.w, self.sd = np.zeros(NF), np.ones(NF)
        self.use_offset, self.shrink = False, 0.0
        self.cv: dict = {}

    def predictor(self, names):
        return LearnedPredictor(self)

    # the score, for steps at once -------------------------------------------------------
    def logits(self, st: _Steps, use_offset: bool, lam: float) -> np.ndarray:
        """Scores (m, n) of steps with or without the stop offset, at shrinkage lam."""
        if not use_offset:
            return -self.beta0 * goal_excess(st.p, st.S, st.L, st.objs)
        return self._logits(st.p, st.v, st.S, st.L, st.objs + self.offset, lam, self.beta1, self.w / self.sd)

    @staticmethod
    def _logits(p, v, S, L, G, lam: float, beta: float, wsd: np.ndarray) -> np.ndarray:
        ex, F, tr = goal_features(p, v, S, L, G)
        learned = (wsd @ F.reshape(NF, -1)).reshape(ex.shape)
        return learned * (lam * tr / (tr + GATE))[:, None] - beta * ex

    # training ---------------------------------------------------------------------------
    def _fit_parts(self, data: list[_Steps]) -> None:
        rows = sum(len(st.y) for st in data)

        def nll0(log_beta):
            return sum(float(_nll(-np.exp(log_beta) * goal_excess(st.p, st.S, st.L, st.objs), st.y).sum())
                       for st in data) / rows

        self.beta0 = float(np.exp(minimize_scalar(nll0, bounds=(np.log(0.1), np.log(1000.0)),
                                                  method="bounded", options={"xatol": 1e-3}).x))

        def nll1(th):
            b, off = np.exp(th[0]), th[1:]
            return sum(float(_nll(-b * goal_excess(st.p, st.S, st.L, st.objs + off), st.y).sum())
                       for st in data) / rows

        res = minimize(nll1, np.array([np.log(self.beta0), 0.0, 0.0, 0.0]), method="L-BFGS-B",
                       bounds=[(np.log(0.1), np.log(1000.0))] + [(-MAX_OFFSET, MAX_OFFSET)] * 3)
        self.beta1, self.offset = float(np.exp(res.x[0])), np.array(res.x[1:])
        parts = []
        for st in data:
            ex, F, tr = goal_features(st.p, st.v, st.S, st.L, st.objs + self.offset)
            parts.append((-self.beta1 * ex, F, tr / (tr + GATE), st.y))
        allF = np.concatenate([F.reshape(NF, -1) for _, F, _, _ in parts], axis=1)
        self.sd = np.maximum(allF.std(axis=1), 1e-6)
        scaled = [(b, F / self.sd[:, None, None] * g[None, :, None], y) for b, F, g, y in parts]

        def loss(wv):
            total, grad = 0.0, np.zeros(NF)
            for base, Fg, y in scaled:
                z = base + np.tensordot(wv, Fg, 1)
                z = z - z.max(axis=1, keepdims=True)
                lse = np.log(np.exp(z).sum(axis=1))
                total += float(np.sum(lse - z[np.arange(len(y)), y]))
                P = np.exp(z - lse[:, None])
                P[np.arange(len(y)), y] -= 1.0
                grad += np.einsum("mn,kmn->k", P, Fg)
            return total / rows + L2 * float(wv @ wv), grad / rows + 2 * L2 * wv

        self.w = np.array(minimize(loss, np.zeros(NF), jac=True, method="L-BFGS-B").x)

    def fit(self, trials, seed=0, progress=None):
        trials = list(trials)
        what, groups = trial_groups(trials)
        data = record(trials, groups, self.filter_params)
        if not data:
            raise ValueError("no motion found in the training trials")
        group_ids = sorted({int(g) for st in data for g in st.group})  # the groups with motion
        n_groups = len(group_ids)
        index = {g: k for k, g in enumerate(group_ids)}
        fold_of = {g: k % FOLDS for g, k in index.items()}  # leave one out when few
        folds = sorted(set(fold_of.values()))
        losses = np.zeros((n_groups, len(CANDIDATES)))
        counts = np.zeros(n_groups)
        if len(folds) >= 2:
            for f in folds:
                held = [np.array([fold_of[int(g)] == f for g in st.group], bool) for st in data]
                self._fit_parts([st.take(~h) for st, h in zip(data, held) if (~h).any()])
                for st, h in zip(data, held):
                    if not h.any():
                        continue
                    te = st.take(h)
                    gi = np.array([index[int(g)] for g in te.group])
                    np.add.at(counts, gi, 1.0)
                    for j, (off, lam) in enumerate(CANDIDATES):
                        np.add.at(losses[:, j], gi, _nll(self.logits(te, off, lam), te.y))
                if progress:
                    progress(f"cross-validation fold {f + 1}/{len(folds)}")
            per_group = losses / np.maximum(counts, 1.0)[:, None]
            self.use_offset, self.shrink = CANDIDATES[one_se_choice(per_group)]
            self.cv = {"groups": what, "n_groups": n_groups, "candidates": [list(c) for c in CANDIDATES],
                       "loss": [round(float(v), 6) for v in per_group.mean(axis=0)],
                       "loss_by_group": [[round(float(v), 6) for v in row] for row in per_group]}
        else:
            self.use_offset, self.shrink = False, 0.0
            self.cv = {"groups": what, "n_groups": n_groups, "candidates": [list(c) for c in CANDIDATES], "loss": []}
        self._fit_parts(data)
        if progress:
            progress(f"offset {'on' if self.use_offset else 'off'}, λ {self.shrink} chosen over {n_groups} {what} groups")
        return self

    def with_choice(self, use_offset: bool, lam: float) -> LearnedModel:
        """The same fitted parts with another candidate (studies and the bench)."""
        return LearnedModel._from_params({**self._params(), "use_offset": use_offset, "shrink": float(lam)},
                                         self.filter_params)

    # serialisation ----------------------------------------------------------------------
    def _params(self):
        return {"features": list(LEARNED_FEATURES), "gate": GATE, "beta0": self.beta0, "beta1": self.beta1,
                "offset": self.offset.tolist(), "w": self.w.tolist(), "sd": self.sd.tolist(),
                "use_offset": self.use_offset, "shrink": self.shrink, "cv": self.cv}

    @classmethod
    def _from_params(cls, d, filter_params):
        if list(d["features"]) != list(LEARNED_FEATURES):
            raise ValueError("its features are not this version's")
        if d.get("gate", GATE) != GATE:
            raise ValueError(f"gate must be {GATE}")
        m = cls(filter_params)
        for k in ("beta0", "beta1"):
            b = d[k]
            if isinstance(b, bool) or not isinstance(b, (int, float)) or not 0.1 <= b <= 1000.0:
                raise ValueError(f"{k} must be a number from 0.1 to 1000")
            setattr(m, k, float(b))
        m.offset = check_array(d["offset"], (3,), "offset")
        if np.any(np.abs(m.offset) > MAX_OFFSET):
            raise ValueError(f"offset must be within {MAX_OFFSET} m on each axis")
        m.w = check_array(d["w"], (NF,), "w")
        m.sd = check_array(d["sd"], (NF,), "sd")
        if np.any(m.sd <= 0):
            raise ValueError("sd must be positive")
        lam = d["shrink"]
        if isinstance(lam, bool) or not isinstance(lam, (int, float)) or not 0.0 <= lam <= 1.0:
            raise ValueError("shrink must be a number from 0 to 1")
        m.shrink = float(lam)
        if not isinstance(d["use_offset"], bool):
            raise ValueError("use_offset must be true or false")
        m.use_offset = d["use_offset"]
        m.cv = d.get("cv", {}) if isinstance(d.get("cv", {}), dict) else {}
        return m


def one_se_choice(per_group: np.ndarray) -> int:
    """The candidate (column) to keep, by the held-out losses per group (rows): the first,
    in order of CANDIDATES, whose loss is within one standard error (over the groups, of
    its difference to the best one's) of the best: doubt favours `mincost`."""
    mean = per_group.mean(axis=0)
    best = int(np.argmin(mean))
    n = per_group.shape[0]
    for j in range(per_group.shape[1]):
        diff = per_group[:, j] - per_group[:, best]
        se = float(diff.std(ddof=1) / np.sqrt(n)) if n > 1 else 0.0
        if float(diff.mean()) <= se:
            return j
    return best


class LearnedPredictor(Predictor):
    def __init__(self, model: LearnedModel):
        self.m = model
        self.lam = model.shrink
        self.mincost = not model.use_offset
        self.beta = model.beta1
        self.wsd = (model.w / model.sd).tolist()
        self.offset = model.offset
        super().__init__(model.filter_params)

    def _reset_state(self):
        self._objects: bytes | None = None
        self._goals: list = []

    def _score(self, t, dt, objects):
        m, k = self.m, self.kin
        if self.mincost:  # exactly mincost
            return softmax(-m.beta0 * mincost_excess(k, objects))
        raw = objects.tobytes()
        if raw != self._objects:
            self._objects, self._goals = raw, (objects + self.offset).tolist()
        if len(self._goals) > MAX_FLOAT_OBJECTS:  # many objects: numpy's arrays pay
            z = LearnedModel._logits(np.array([k.filter.pos]), np.array([k.filter.vel]), k.start[None, :],
                                     np.array([k.path]), np.array(self._goals)[None], self.lam, self.beta,
                                     np.array(self.wsd))[0]
            return softmax(z)
        z = step_scores(k.filter.pos, k.filter.vel, k.start.tolist(), k.path, self._goals, self.beta, self.wsd,
                        self.lam)
        top = max(z)
        e = [math.exp(s - top) for s in z]
        tot = sum(e)
        return np.array([x / tot for x in e])
