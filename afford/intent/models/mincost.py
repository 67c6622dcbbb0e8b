"""`mincost`: the training-free minimum-cost goal predictor (Dragan & Srinivasa 2013).

P(g | ξ_S→Q) ∝ exp(−C(ξ_S→Q) − C*(Q→g)) / exp(−C*(S→g)) with the Euclidean cost
C = β · length: log P(g) = −β (L + |Q − g| − |S − g|) + const, with S the start of the
current movement, Q the hand now and L the path length from S to Q (features.Kinematics).
Uniform prior over the objects. The rationality β [1/m] is the one parameter, fitted by
maximum likelihood on the training trials' motion.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize_scalar

from afford.intent.models.base import IntentModel, Predictor, softmax, training_mask


def excess(kin, objects: np.ndarray) -> np.ndarray:
    """L + |Q − g| − |S − g| per object [m] (≥ 0 up to filter noise)."""
    d = np.linalg.norm(objects - kin.pos, axis=1)
    d0 = np.linalg.norm(objects - kin.start, axis=1)
    return kin.path + d - d0


class MinCostPredictor(Predictor):
    def __init__(self, model: MinCost):
        self.beta = model.beta
        super().__init__(model.filter_params)

    def _score(self, t, dt, objects):
        return softmax(-self.beta * excess(self.kin, objects))


class MinCost(IntentModel):
    kind = "mincost"

    def __init__(self, beta: float = 20.0, filter_params=None):
        super().__init__(filter_params)
        self.beta = float(beta)

    def predictor(self, names):
        return MinCostPredictor(self)

    def fit(self, trials, seed=0, progress=None):
        rows = []  # (excess per object, label) at each training sample
        for tr in trials:
            mask = training_mask(tr)
            pr = MinCostPredictor(self)
            for k in range(len(tr.t)):
                pr.kin.update(float(tr.t[k]), tr.x[k])
                if mask[k]:
                    rows.append((excess(pr.kin, tr.objects), tr.label))
        if not rows:
            raise ValueError("no motion found in the training trials")

        groups: dict[int, list] = {}
        for e, y in rows:
            groups.setdefault(len(e), []).append((e, y))
        data = [(np.array([e for e, _ in g]), np.array([y for _, y in g])) for g in groups.values()]

        def nll(log_beta):
            b, total = np.exp(log_beta), 0.0
            for E, Y in data:
                z = -b * E
                z = z - z.max(axis=1, keepdims=True)
                total -= float(np.sum(z[np.arange(len(Y)), Y] - np.log(np.exp(z).sum(axis=1))))
            return total / len(rows)

        res = minimize_scalar(nll, bounds=(np.log(0.1), np.log(1000.0)), method="bounded",
                              options={"xatol": 1e-3})
        self.beta = float(np.exp(res.x))
        return self

    def _params(self):
        return {"beta": self.beta}

    @classmethod
    def _from_params(cls, d, filter_params):
        beta = float(d["beta"])
        if not np.isfinite(beta) or beta <= 0:
            raise ValueError("beta must be a positive number")
        return cls(beta, filter_params)
