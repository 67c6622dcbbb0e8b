"""`default`: one scorer with shared weights, applied to each object, softmax across them.

Each object's row of features goes through the same small network, score = a·f + w·tanh(W f + b);
the probabilities are softmax(score / T) over however many objects the scene has, whatever
their names. With the scale-free features the score is min-cost's logp + g (a·z + w·tanh(W z + b)),
g = L/R / (L/R + gate), and the features of LATE_FEATURES enter z shrunk by
L/R / (L/R + late_gate). Trained once by maximum likelihood (L-BFGS, L2 penalty); the
temperature T is then fitted on held-out trials so that the probabilities are calibrated.

Two feature sets (the file names its features, so either loads):
- `scale_free` (features_scale_free; the default): no metres or seconds of
  the person; training samples of the first EARLY_FRACTION of each reach (onset to end of
  motion, onset.trial_onset) weigh `early_weight`;
- `v1` (features.object_features: eq. 5, the excess, the miss distance, a 0.25 s heading,
  speed, contrasts; the first model): samples of the first EARLY seconds weigh `early_weight`.
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.optimize import minimize, minimize_scalar
from threadpoolctl import threadpool_limits  # type: ignore[import-untyped]  # no py.typed, no stubs

from afford.intent.direction_fit import FittedKinematics
from afford.intent.features import FEATURES, object_features
from afford.intent.features_scale_free import (
    FEATURES_SCALE_FREE,
    FEATURES_SCALE_FREE_FIT,
    ScaleFreeState,
    scale_free_features,
)
from afford.intent.models.model_base import (
    IntentModel,
    Predictor,
    check_array,
    motion_window,
    softmax,
)
from afford.intent.onset import trial_onset

MAX_HIDDEN = 1024  # units: a model file asking for more is refused before anything is allocated
HEADING_TAU = 0.25  # [s] time constant of the heading's running mean
EARLY = 0.6  # [s] after onset: samples this early weigh `early_weight` in training (v1)
EARLY_FRACTION = 0.4  # of the reach's time: samples this early weigh `early_weight` (scale_free)
FEATURE_SETS = {"v1": FEATURES, "scale_free": FEATURES_SCALE_FREE, "scale_free_fit": FEATURES_SCALE_FREE_FIT}
# the recipe of `DefaultModel()` and of the shipped file (studies/NOTEBOOK.md: what each gave)
SHIPPED_FEATURES = "scale_free_fit"
SHIPPED_GATE = 0.3  # the learned part weighs L/R / (L/R + 0.3)
SHIPPED_L2 = 0.01
# features that say which of the objects along the hand's way (distance, progress) or how
# well the velocity points at each: the learned part sees them at L/R / (L/R + late_gate)
# of their deviation from the training mean (early on, trained on bowed reaches, they made
# the model pick nearer objects on straight ones; docs/intent.md)
LATE_FEATURES = ("d", "d_rel", "progress", "cos", "cos_rel", "miss", "miss_rel", "bow_cos", "bow_rel")
SHIPPED_LATE_GATE = 1.0
TRAIN_RATE = 15.0  # [Hz] scoring steps that teach (scale_free; the run time scores at 30 Hz)


@functools.cache
def _late_columns(feature_set: str) -> tuple[int, np.ndarray]:
    """The columns of `travelled` and of LATE_FEATURES in a feature set (looked up once, not
    at every scoring step)."""
    names = FEATURE_SETS[feature_set]
    return names.index("travelled"), np.array([names.index(c) for c in LATE_FEATURES])


LOGP, TRAVELLED = FEATURES_SCALE_FREE.index("logp"), FEATURES_SCALE_FREE.index("travelled")


class DefaultPredictor(Predictor):
    def __init__(self, model: DefaultModel):
        self.m = model
        super().__init__(model.filter_params)
        if model.feature_set == "scale_free_fit":
            self.kin = FittedKinematics(model.filter_params)
            self.reset()

    def _reset_state(self):
        self.heading: np.ndarray | None = None
        self.sf = ScaleFreeState()

    def features(self, dt: float, objects: np.ndarray) -> np.ndarray:
        if self.m.feature_set != "v1":
            return scale_free_features(self.kin, objects, self.sf)
        fresh = self.heading is None or dt <= 0
        k = dt / (HEADING_TAU + dt) if dt > 0 else 1.0
        feats, self.heading = object_features(self.kin, objects, None if fresh else self.heading, k)
        return feats

    def _score(self, t, dt, objects):
        return softmax(self.m.scores(self.features(dt, objects)) / self.m.temperature)


class _Recorder(DefaultPredictor):
    """Runs the same pipeline over a trial and keeps the features at each scoring step.

    For the scale-free features it scores at TRAIN_RATE, half the run time's rate: the
    filter still sees every sample, the heading's mean runs over path length (so it does
    not depend on the step rate), neighbouring steps are nearly the same example, and the
    features are most of the training time."""

    def __init__(self, model: DefaultModel):
        if model.feature_set != "v1":
            self.score_rate = TRAIN_RATE
        super().__init__(model)

    def _reset_state(self):
        super()._reset_state()
        self.rows: list[tuple[float, np.ndarray]] = []

    def _score(self, t, dt, objects):
        self.rows.append((t, self.features(dt, objects)))
        return np.full(len(objects), 1.0 / len(objects))


class DefaultModel(IntentModel):
    kind = "default"

    def __init__(self, hidden: int = 12, l2: float = SHIPPED_L2, filter_params=None,
                 early_weight: float = 2.0, feature_set: str = SHIPPED_FEATURES, gate: float = SHIPPED_GATE,
                 late_gate: float = SHIPPED_LATE_GATE):
        super().__init__(filter_params)
        if feature_set not in FEATURE_SETS:
            raise ValueError(f"unknown feature set {feature_set!r} (expected one of {', '.join(FEATURE_SETS)})")
        self.hidden, self.l2, self.early_weight = hidden, l2, early_weight
        self.feature_set = feature_set
        self.gate = gate  # the learned part weighs L/R / (L/R + gate) (0: always 1)
        self.late_gate = late_gate  # LATE_FEATURES count L/R / (L/R + late_gate) (0: always 1)
        f = self.n_features
        self.mu, self.sd = np.zeros(f), np.ones(f)
        self.a, self.W = np.zeros(f), np.zeros((f, hidden))
        self.b, self.w = np.zeros(hidden), np.zeros(hidden)
        self.temperature = 1.0

    @property
    def n_features(self) -> int:
        return len(FEATURE_SETS[self.feature_set])

    def predictor(self, names):
        return DefaultPredictor(self)

    def prior(self, feats: np.ndarray) -> np.ndarray:
        """The fixed part of the score: min-cost's goal log-likelihood (scale_free), or 0.

        The learned part adds to it, so the L2 penalty pulls the model towards `mincost`,
        not towards uniform: where the training people say nothing, min-cost's answer stands.
        """
        if self.feature_set == "v1":
            return np.zeros(feats.shape[:-1])
        return feats[..., LOGP]

    def weight(self, feats: np.ndarray) -> np.ndarray:
        """How much the learned part counts, per row of objects: L/R / (L/R + gate), so
        that at the start of a reach min-cost's answer speaks alone (1 with gate 0)."""
        if self.gate <= 0 or self.feature_set == "v1":
            return np.ones(feats.shape[:-2])
        tr = feats[..., 0, TRAVELLED]
        return tr / (tr + self.gate)

    def standardised(self, feats: np.ndarray) -> np.ndarray:
        """(feats − mu) / sd, with LATE_FEATURES shrunk towards 0 (the training mean) by
        L/R / (L/R + late_gate): early in a movement they say little to the learned part."""
        z = (feats - self.mu) / self.sd
        if self.late_gate <= 0 or self.feature_set == "v1":
            return z
        travelled, late = _late_columns(self.feature_set)
        tr = feats[..., travelled]
        z[..., late] *= (tr / (tr + self.late_gate))[..., None]
        return z

    def scores(self, feats: np.ndarray) -> np.ndarray:
        z = self.standardised(feats)
        g = self.weight(feats)[..., None]
        return self.prior(feats) + g * (z @ self.a + np.tanh(z @ self.W + self.b) @ self.w)

    # training ---------------------------------------------------------------------
    def _examples(self, trials, progress):
        groups: dict[int, tuple[list, list]] = {}
        for i, tr in enumerate(trials):
            rec = _Recorder(self)
            for t, x in zip(tr.t, tr.x):
                rec.update(float(t), x, tr.objects)
            if self.feature_set == "v1":
                mask, onset = motion_window(tr)
                early = onset + EARLY if onset is not None else -np.inf
            else:  # onset and end from the speed profile, cut trials included
                on = trial_onset(tr.t, tr.x)
                onset = on.time if on.status != "none" else None
                end = on.end if on.end is not None else float(tr.t[-1])
                mask = (tr.t >= on.time - 0.1) & (tr.t <= on.time + 2.0) if onset is not None else tr.t < -np.inf
                early = on.time + EARLY_FRACTION * (end - on.time)
            keep = set(np.asarray(tr.t)[mask].tolist())
            g = groups.setdefault(len(tr.names), ([], [], []))
            for t, f in rec.rows:
                if t in keep:
                    g[0].append(f)
                    g[1].append(tr.label)
                    g[2].append(self.early_weight if t <= early else 1.0)
            if progress and i % 100 == 0:
                progress(f"features {i}/{len(trials)}")
        return [(np.array(X), np.array(y), np.array(w)) for X, y, w in groups.values() if X]

    def _unpack(self, th):
        f, h = self.n_features, self.hidden
        a = th[:f]
        W = th[f:f + f * h].reshape(f, h)
        b = th[f + f * h:f + f * h + h]
        w = th[f + f * h + h:]
        return a, W, b, w

    def _loss(self, th, data, n_rows):
        a, W, b, w = self._unpack(th)
        loss, ga, gW, gb, gw = 0.0, 0 * a, 0 * W, 0 * b, 0 * w
        for Z, y, sw, base, g in data:
            A = np.tanh(Z @ W + b)
            s = base + g[:, None] * (Z @ a + A @ w)
            s = s - s.max(axis=1, keepdims=True)
            lse = np.log(np.exp(s).sum(axis=1))
            loss -= float(np.sum(sw * (s[np.arange(len(y)), y] - lse)))
            G = np.exp(s - lse[:, None])
            G[np.arange(len(y)), y] -= 1.0
            G *= (sw * g)[:, None]
            # flattened to (rows x objects, ·) so that the sums are matrix products (BLAS)
            Z2, A2, G2 = Z.reshape(-1, Z.shape[-1]), A.reshape(-1, A.shape[-1]), G.reshape(-1)
            ga += Z2.T @ G2
            gw += A2.T @ G2
            dZ = (G2[:, None] * w) * (1 - A2 * A2)
            gW += Z2.T @ dZ
            gb += dZ.sum(axis=0)
        grad = np.concatenate([ga, gW.ravel(), gb, gw]) / n_rows + 2 * self.l2 * th
        return loss / n_rows + self.l2 * float(th @ th), grad

    def fit(self, trials, seed=0, progress=None):
        trials = list(trials)
        # hold out whole layouts (every fifth distinct object placement) for the temperature,
        # so that it is fitted on scenes the weights have not seen
        layouts: dict[bytes, int] = {}
        for tr in trials:
            layouts.setdefault(np.round(tr.objects, 4).tobytes(), len(layouts))
        held_out = [layouts[np.round(tr.objects, 4).tobytes()] % 5 == 4 for tr in trials]
        held = [tr for tr, h in zip(trials, held_out) if h]
        train = [tr for tr, h in zip(trials, held_out) if not h] or trials
        data = self._examples(train, progress)
        if not data:
            raise ValueError("no motion found in the training trials")
        allrows = np.concatenate([X.reshape(-1, X.shape[-1]) for X, _, _ in data])
        self.mu = allrows.mean(axis=0)
        self.sd = np.maximum(allrows.std(axis=0), 1e-6)
        data = [(self.standardised(X), y, w, self.prior(X), self.weight(X)) for X, y, w in data]
        n_rows = float(sum(w.sum() for _, _, w, _, _ in data))
        rng = np.random.default_rng(seed)
        f, h = self.n_features, self.hidden
        th0 = rng.normal(0.0, 0.3, f + f * h + h + h)
        th0[:f] = 0.0
        # one BLAS thread: the matrices are small, and threads only contend on a shared machine
        with threadpool_limits(1):
            res = minimize(self._loss, th0, args=(data, n_rows), jac=True, method="L-BFGS-B",
                           options={"maxiter": 300 if self.feature_set != "v1" else 400})
        self.a, self.W, self.b, self.w = (np.array(v) for v in self._unpack(res.x))
        if progress:
            progress(f"fitted: loss {res.fun:.4f} after {res.nit} iterations")
        if held:
            self._fit_temperature(held, progress)
        return self

    def _fit_temperature(self, held, progress):
        self.temperature = 1.0
        S = [(self.scores(X), y) for X, y, _ in self._examples(held, None)]

        def nll(T):
            tot = 0.0
            for s, y in S:
                z = s / T
                z = z - z.max(axis=1, keepdims=True)
                tot -= float(np.sum(z[np.arange(len(y)), y] - np.log(np.exp(z).sum(axis=1))))
            return tot

        self.temperature = float(minimize_scalar(nll, bounds=(0.2, 5.0), method="bounded").x)
        if progress:
            progress(f"temperature {self.temperature:.3f}")

    # serialisation ----------------------------------------------------------------
    def _params(self):
        return {"features": list(FEATURE_SETS[self.feature_set]), "hidden": self.hidden, "l2": self.l2,
                "early_weight": self.early_weight, "gate": self.gate, "late_gate": self.late_gate,
                "mu": self.mu.tolist(), "sd": self.sd.tolist(), "a": self.a.tolist(),
                "W": self.W.tolist(), "b": self.b.tolist(), "w": self.w.tolist(),
                "temperature": self.temperature}

    @classmethod
    def _from_params(cls, d, filter_params):
        names = list(d["features"])
        sets = [k for k, v in FEATURE_SETS.items() if list(v) == names]
        if not sets:
            raise ValueError("its features are not this version's")
        h = d["hidden"]
        if isinstance(h, bool) or not isinstance(h, int) or not 1 <= h <= MAX_HIDDEN:
            raise ValueError(f"hidden must be a whole number of units from 1 to {MAX_HIDDEN}")
        gate = d.get("gate", 0.0)  # files before the gate have none: 0
        if isinstance(gate, bool) or not isinstance(gate, (int, float)) or not 0.0 <= gate <= 100.0:
            raise ValueError("gate must be a number from 0 to 100")
        late = d.get("late_gate", 0.0)  # files before it have none: 0
        if isinstance(late, bool) or not isinstance(late, (int, float)) or not 0.0 <= late <= 100.0:
            raise ValueError("late_gate must be a number from 0 to 100")
        m = cls(h, float(d["l2"]), filter_params, float(d.get("early_weight", 1.0)), sets[0], float(gate),
                float(late))
        f = m.n_features
        m.mu = check_array(d["mu"], (f,), "mu")
        m.sd = check_array(d["sd"], (f,), "sd")
        if np.any(m.sd <= 0):
            raise ValueError("sd must be positive")
        m.a = check_array(d["a"], (f,), "a")
        m.W = check_array(d["W"], (f, h), "W")
        m.b = check_array(d["b"], (h,), "b")
        m.w = check_array(d["w"], (h,), "w")
        m.temperature = float(d["temperature"])
        if not np.isfinite(m.temperature) or m.temperature <= 0:
            raise ValueError("temperature must be positive")
        return m
