"""`paper`: the paper's classifier, a one-hidden-layer network of 30 on 1 s of eq. 5 features.

Input: eq. 5 (d, ḋ, θ for each object, objects in name order) at 10 instants spanning the
last second (interpolated from the scoring steps; before a second has passed, the earliest
value repeats), standardised. Output: one class per object slot, so the object count is
fixed at training (a scene with another count is refused) and slots follow name order.
scikit-learn's MLPClassifier (tanh, as Matlab's patternnet) trains it; the weights are
stored as plain arrays and the forward pass is numpy, so no pickle is ever loaded.
"""

from __future__ import annotations

import numpy as np

from afford.errors import InputError
from afford.intent.features import eq5
from afford.intent.models.base import IntentModel, Predictor, check_array, softmax, training_mask

SEGMENT = 1.0  # [s] the paper's segment length
STEPS = 10  # instants per segment


class PaperPredictor(Predictor):
    def __init__(self, model: PaperModel, names):
        if len(names) != model.n_objects:
            raise InputError(f"the paper model was trained on {model.n_objects} objects; "
                             f"this scene has {len(names)}")
        self.m = model
        self.order = np.argsort(np.array(list(names), dtype=object)).astype(int)
        super().__init__(model.filter_params)

    def _reset_state(self):
        self.times: list[float] = []
        self.rows: list[np.ndarray] = []

    def segment(self, t: float, objects: np.ndarray) -> np.ndarray:
        d, dd, th = eq5(self.kin.pos, self.kin.vel, objects[self.order])
        self.times.append(t)
        self.rows.append(np.concatenate([d, dd, th]))
        while len(self.times) > 2 and self.times[1] < t - SEGMENT - 0.1:
            del self.times[0], self.rows[0]  # keep just over one segment
        ts = np.asarray(self.times)
        rows = np.asarray(self.rows)
        grid = t - SEGMENT + SEGMENT * np.arange(1, STEPS + 1) / STEPS
        seg = np.stack([np.interp(grid, ts, rows[:, j]) for j in range(rows.shape[1])], axis=1)
        return seg.ravel()

    def _score(self, t, dt, objects):
        p = self.m.forward(self.segment(t, objects)[None, :])[0]
        out = np.empty_like(p)
        out[self.order] = p  # slot k is the k-th name in sorted order
        return out


class _Recorder(PaperPredictor):
    def _reset_state(self):
        super()._reset_state()
        self.samples: list[tuple[float, np.ndarray]] = []

    def _score(self, t, dt, objects):
        self.samples.append((t, self.segment(t, objects)))
        return np.full(len(objects), 1.0 / len(objects))


class PaperModel(IntentModel):
    kind = "paper"

    def __init__(self, n_objects: int = 3, filter_params=None):
        super().__init__(filter_params)
        self.n_objects = n_objects
        self.mu = self.sd = None
        self.weights: list[np.ndarray] = []
        self.biases: list[np.ndarray] = []

    def predictor(self, names):
        return PaperPredictor(self, names)

    def forward(self, X: np.ndarray) -> np.ndarray:
        h = (X - self.mu) / self.sd
        for W, b in zip(self.weights[:-1], self.biases[:-1]):
            h = np.tanh(h @ W + b)
        z = h @ self.weights[-1] + self.biases[-1]
        if z.shape[1] == 1:  # two classes: scikit-learn's single logistic output
            p1 = 1.0 / (1.0 + np.exp(-z[:, 0]))
            return np.stack([1 - p1, p1], axis=1)
        return softmax(z)

    def fit(self, trials, seed=0, progress=None):
        from sklearn.neural_network import MLPClassifier

        trials = list(trials)
        counts = {len(tr.names) for tr in trials}
        if len(counts) != 1:
            raise InputError(f"the paper model needs one object count; the dataset has {sorted(counts)}")
        self.n_objects = counts.pop()
        X, y = [], []
        for i, tr in enumerate(trials):
            rec = _Recorder(self, tr.names)
            for t, x in zip(tr.t, tr.x):
                rec.update(float(t), x, tr.objects)
            keep = set(np.asarray(tr.t)[training_mask(tr, 0.0, 1.5)].tolist())
            slot = int(np.nonzero(rec.order == tr.label)[0][0])
            for t, seg in rec.samples:
                if t in keep:
                    X.append(seg)
                    y.append(slot)
            if progress and i % 100 == 0:
                progress(f"segments {i}/{len(trials)}")
        X, y = np.array(X), np.array(y)
        self.mu, self.sd = X.mean(axis=0), np.maximum(X.std(axis=0), 1e-6)
        clf = MLPClassifier(hidden_layer_sizes=(30,), activation="tanh", max_iter=300,
                            early_stopping=True, random_state=seed)
        clf.fit((X - self.mu) / self.sd, y)
        if len(clf.classes_) != self.n_objects:
            raise InputError("the paper model needs every object slot to be a target at least once")
        self.weights = [np.array(W) for W in clf.coefs_]
        self.biases = [np.array(b) for b in clf.intercepts_]
        return self

    def _params(self):
        return {"n_objects": self.n_objects, "mu": self.mu.tolist(), "sd": self.sd.tolist(),
                "weights": [W.tolist() for W in self.weights],
                "biases": [b.tolist() for b in self.biases]}

    @classmethod
    def _from_params(cls, d, filter_params):
        n = int(d["n_objects"])
        if n < 2:
            raise ValueError("n_objects must be at least 2")
        m = cls(n, filter_params)
        f = 3 * n * STEPS
        m.mu = check_array(d["mu"], (f,), "mu")
        m.sd = check_array(d["sd"], (f,), "sd")
        if np.any(m.sd <= 0):
            raise ValueError("sd must be positive")
        if len(d["weights"]) != 2 or len(d["biases"]) != 2:
            raise ValueError("one hidden layer expected")
        W1 = check_array(d["weights"][0], (f, None), "weights[0]")
        h = W1.shape[1]
        out = 1 if n == 2 else n
        m.weights = [W1, check_array(d["weights"][1], (h, out), "weights[1]")]
        m.biases = [check_array(d["biases"][0], (h,), "biases[0]"),
                    check_array(d["biases"][1], (out,), "biases[1]")]
        return m
