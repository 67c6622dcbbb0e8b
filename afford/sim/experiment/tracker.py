"""A Kinect-like hand tracker in real time: what the robot's reference is, tick by tick.

The same model as `afford.intent.operator.observe` (latency, timestamp jitter, tremor, noise
with lag-one correlation, outliers, dropouts; all from OperatorParams), drawn in advance for
a whole trial so that two runs with the same draws see the same noise sample for sample,
and read causally: at time t the reference is the newest sample taken at or before t (zero-
order hold, as a real-time loop has no later sample to interpolate towards), and NaN (a
tracking gap: the supervisor holds the robot) when that sample is older than `max_gap`.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from afford.intent.operator import OperatorParams


class Tracker:
    """Tracked samples of a hand whose true position is a function of time.

    Args:
        rng: the draws' generator (used only here, at construction).
        params: the simulated operator's parameters (tracking part).
        duration: how long to draw samples for [s].
        max_gap: a sample older than this gives a gap [s].
    """

    def __init__(self, rng: np.random.Generator, params: OperatorParams, duration: float,
                 max_gap: float = 0.1):
        u = lambda r: float(rng.uniform(*r))  # noqa: E731
        self.latency = u(params.latency)
        self.sigma = u(params.sigma)
        n = int(np.ceil(duration * params.rate)) + 2
        t = np.arange(n) / params.rate + rng.normal(0.0, params.jitter, n)
        t[0] = 0.0
        t = np.maximum.accumulate(t) + np.arange(n) * 1e-6
        e = rng.normal(0.0, self.sigma, (n, 3))
        rho = params.noise_corr
        for j in range(1, n):
            e[j] = rho * e[j - 1] + np.sqrt(1 - rho * rho) * e[j]
        for k in np.nonzero(rng.uniform(size=n) < params.outlier_rate)[0]:
            d = rng.normal(size=3)
            e[k] += u(params.outlier_size) * d / np.linalg.norm(d)
        f = rng.uniform(*params.tremor_freq, size=3)
        e += params.tremor_amp * np.sin(2 * np.pi * np.outer(t, f) + rng.uniform(0, 2 * np.pi, 3))
        keep = np.ones(n, bool)
        for k in np.nonzero(rng.uniform(size=n) < params.dropout_rate)[0]:
            keep[k:k + int(rng.integers(params.dropout_len[0], params.dropout_len[1] + 1))] = False
        keep[0] = True
        self.t, self.noise, self.keep = t, e, keep
        self.max_gap = max_gap
        self._k = -1
        self._last: np.ndarray | None = None
        self._last_t = -np.inf

    def reference(self, t: float, hand: Callable[[float], np.ndarray]) -> np.ndarray:
        """The reference at time t [s]: the newest good sample of `hand` (true position at a
        time [s] -> (3,) [m]), or NaN in a tracking gap."""
        while self._k + 1 < len(self.t) and self.t[self._k + 1] <= t + 1e-12:
            self._k += 1
            if self.keep[self._k]:
                ts = self.t[self._k]
                self._last = hand(ts - self.latency) + self.noise[self._k]
                self._last_t = ts
        if self._last is None or t - self._last_t > self.max_gap:
            return np.full(3, np.nan)
        return self._last
