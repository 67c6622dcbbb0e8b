"""The classifiers' one interface: `fit` on trials, a stateful per-tick `Predictor`, and a
JSON form (a `kind` and a `format`; never pickle).

A Predictor takes every sample (t [s], hand position [m], object positions (n, 3) [m]) and
returns probabilities over the n objects (summing to one). The hand filter runs on every
sample; the model itself is re-evaluated at most `SCORE_RATE` times a second (between, the
last answer stands), so a 1 kHz loop costs little and the model sees the same history
whatever the input rate.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from typing import ClassVar

import numpy as np

from afford.errors import DataError
from afford.intent.dataset import Trial
from afford.intent.features import Kinematics
from afford.intent.velocity import FILTER_RANGES, FilterParams, detect_onset
from afford.untrusted.describe import describe

FORMAT = 1
SCORE_RATE = 30.0  # [Hz] model evaluations per second at most
Progress = Callable[[str], None] | None


class Predictor(ABC):
    """Per-tick prediction for one stream of samples; `reset` between streams."""

    score_rate: float = SCORE_RATE  # [Hz] model evaluations per second at most

    def __init__(self, filter_params: FilterParams):
        self.kin = Kinematics(filter_params)
        self.reset()

    def reset(self) -> None:
        self.kin.reset()
        self._t_score = -np.inf
        self._probs: np.ndarray | None = None
        self._reset_state()

    def _reset_state(self) -> None:
        """Reset the model's own history (per-object state)."""

    def update(self, t: float, x, objects: np.ndarray) -> np.ndarray:
        """One sample; the probabilities over the objects (shape (n,), sum 1)."""
        self.kin.update(t, x)
        n = len(objects)
        if self._probs is None or len(self._probs) != n or self.kin.filter.restarted:
            if self._probs is not None and len(self._probs) != n:
                self._reset_state()
            self._t_score = -np.inf
        if t - self._t_score >= 1.0 / self.score_rate - 1e-9:
            dt = t - self._t_score if np.isfinite(self._t_score) else 0.0
            self._t_score = t
            self._probs = self._score(t, dt, np.asarray(objects, float))
        return self._probs  # type: ignore[return-value]  # scored on the first call

    @abstractmethod
    def _score(self, t: float, dt: float, objects: np.ndarray) -> np.ndarray:
        """Probabilities at a scoring step; dt [s] since the previous one (0 at the first)."""


class IntentModel(ABC):
    """A trained (or training-free) intention classifier."""

    kind: ClassVar[str]

    def __init__(self, filter_params: FilterParams | None = None):
        self.filter_params = filter_params or FilterParams()

    @abstractmethod
    def fit(self, trials: Sequence[Trial], seed: int = 0, progress: Progress = None) -> IntentModel:
        """Fit on labelled trials; returns self."""

    @abstractmethod
    def predictor(self, names: Sequence[str]) -> Predictor:
        """A fresh per-tick predictor for a scene with these object names (in order)."""

    @abstractmethod
    def _params(self) -> dict:
        """The model's own fields for to_dict."""

    @classmethod
    @abstractmethod
    def _from_params(cls, d: dict, filter_params: FilterParams) -> IntentModel:
        """Rebuild from _params' dict; raise KeyError/ValueError/TypeError on a bad one."""

    def to_dict(self) -> dict:
        return {"kind": self.kind, "format": FORMAT, "filter": self.filter_params.to_dict(),
                **self._params()}

    def predict_trial(self, trial: Trial) -> np.ndarray:
        """Probabilities at every sample of a trial, shape (m, n)."""
        pr = self.predictor(trial.names)
        return np.array([pr.update(float(t), x, trial.objects) for t, x in zip(trial.t, trial.x)])


def motion_window(trial: Trial, before: float = 0.1, after: float = 2.0):
    """(mask, onset): the samples that teach, from `before` [s] ahead of the detected onset
    to `after` past it, and that onset [s] (None, with an empty mask, if none is found)."""
    onset = detect_onset(trial.t, trial.x)
    if onset is None:
        return np.zeros(len(trial.t), bool), None
    return (trial.t >= onset - before) & (trial.t <= onset + after), onset


def training_mask(trial: Trial, before: float = 0.1, after: float = 2.0) -> np.ndarray:
    """The mask of motion_window."""
    return motion_window(trial, before, after)[0]


def filter_from_dict(d) -> FilterParams:
    if not isinstance(d, dict):
        raise ValueError("'filter' must be an object")
    fields = FilterParams.__dataclass_fields__
    unknown = set(d) - set(fields)
    if unknown:
        raise ValueError(f"unknown filter fields {sorted(unknown)}")
    vals = {}
    for k, v in d.items():
        low, high, low_ok = FILTER_RANGES[k]
        if (isinstance(v, bool) or not isinstance(v, (int, float)) or not (low <= v <= high)
                or (v == low and not low_ok)):
            raise ValueError(f"filter field {k!r} is {describe(v)}; it must be a number in "
                             f"{'[' if low_ok else '('}{low:g}, {high:g}]")
        vals[k] = int(v) if k == "max_rejects" else float(v)
    return FilterParams(**vals)  # type: ignore[arg-type]  # each field checked above


def check_array(v, shape: tuple, what: str) -> np.ndarray:
    """A finite float array of the given shape (None in shape: any size)."""
    a = np.asarray(v, dtype=float)
    if a.ndim != len(shape) or any(s is not None and s != n for s, n in zip(shape, a.shape)):
        raise ValueError(f"{what} has shape {a.shape}, expected {shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what} has non-finite values")
    return a


def softmax(z: np.ndarray) -> np.ndarray:
    z = z - z.max(axis=-1, keepdims=True)
    e = np.exp(z)
    return e / e.sum(axis=-1, keepdims=True)


def bad_model(path: str, msg: str) -> DataError:
    return DataError(f"not a valid intent model: {msg}", file=path)
