"""The hand's direction of travel fitted over the recent samples: evidence that averages
the tracking noise.

Early in a reach the hand has moved a few millimetres to a couple of centimetres, about
the tracker's noise (3-15 mm a sample). The minimum-cost predictor compares the start
point with the current filtered sample, and the Kalman filter's velocity at that speed
is mostly noise (0.18 m/s per axis at rest). Here the last WINDOW seconds of accepted
samples are fitted, by least squares, with "rest at S until t0, then S + c (t − t0)^p"
(DirectionFit.fit: t0 and p chosen by the residual; t0 before the first sample is the
plain line of a hand already under way), so the start S and the direction c each average
every sample: with σ = 10 mm at 30 Hz a line's slope over 0.5 s has a standard error of
about 0.02 m/s per axis, against a hand speed of 0.1-0.3 m/s at a tenth of the reach.

Under b ~ N(m u_g, σ_b² I) for a displacement b = c h(now) towards g (u_g the unit
direction from S to g), with m estimated by |b|, the goal log-likelihood is
κ cos(b, u_g) with κ = |b|² / σ_b². The reach's bow (11-50° off the line early on, in any
direction) is a second, multiplicative noise: κ = (|b|²/σ_b² − SELECT) / (1 + BOW² |b|²/σ_b²)
(at least 0), so κ never exceeds 1 / BOW² however clean the data, and the selection of
the best-fitting onset among the candidates (which finds a "motion" in pure noise at
|b|²/σ_b² of a few) gives no evidence.
"""

from __future__ import annotations

import functools

import numpy as np

from afford.intent.features import Kinematics
from afford.intent.velocity import FilterParams

WINDOW = 1.0  # [s] of accepted samples the line is fitted over
MIN_SAMPLES = 4  # fewer: no fit (no evidence)
NOISE_FLOOR = 0.002  # [m] smallest per-axis residual noise the fit believes
POWERS = (1, 2, 3)  # of the hinge: constant speed, acceleration, minimum jerk's start
CANDIDATES = 24  # onset times tried
SELECT = 9.0  # squared signal-to-noise that choosing among the candidates reaches on noise alone
BOW = 0.5  # relative spread of the direction from the reach's bow (about tan 27°)


class DirectionFit:
    """Least-squares velocity over the last WINDOW seconds of samples."""

    def __init__(self, window: float = WINDOW):
        self.window = window
        # rows (t, x, y, z) in one array, the window's from _lo to _hi: a fit reads them as
        # a view instead of building an array from a queue of tuples every time
        self._buf = np.empty((64, 4))
        self._lo = self._hi = 0

    @property
    def samples(self) -> np.ndarray:
        """The window's samples, rows (t [s], x, y, z [m]), oldest first."""
        return self._buf[self._lo:self._hi]

    def reset(self) -> None:
        self._lo = self._hi = 0

    def add(self, t: float, x) -> None:
        buf = self._buf
        if self._hi == len(buf):  # full: move the window to the front, growing if it fills half
            k = self._hi - self._lo
            new = np.empty((2 * len(buf), 4)) if 2 * k > len(buf) else buf
            new[:k] = buf[self._lo:self._hi]
            self._buf, self._lo, self._hi, buf = new, 0, k, new
        buf[self._hi] = (t, float(x[0]), float(x[1]), float(x[2]))
        self._hi += 1
        start = t - self.window - 1e-9
        while self._lo < self._hi and buf[self._lo, 0] < start:
            self._lo += 1

    def fit(self) -> tuple[np.ndarray, np.ndarray, float] | None:
        """(direction c, start S [m], variance of each axis of c), or None with too few samples.

        The model: x(t) = S + c h(t), h = max(0, t − t0)^p, for the (t0, p) of least
        squared residual among t0 at the buffer's samples (the hand rested at S until t0)
        or before its first (already moving: p = 1 is the plain line), p in POWERS."""
        n = len(self.samples)
        if n < MIN_SAMPLES:
            return None
        a = self.samples
        t, x = a[:, 0] - a[-1, 0], a[:, 1:]  # t <= 0, now at 0
        # onsets: before the first sample, or at one with at least two samples after it
        idx = _onset_samples(n)
        t0 = np.empty(len(idx) + 1)
        t0[0] = t[0] - 0.1
        t0[1:] = t[idx]
        base = t[None, :] - t0[:, None]
        np.maximum(base, 0.0, out=base)
        H = _powers(base)  # (C, n)
        H /= H[:, -1:]  # h(now) = 1 (now is after every t0): c is the displacement since the rest [m]
        sh, shh = H.sum(axis=1), np.einsum("cn,cn->c", H, H)
        xm = x.sum(axis=0) / n  # as x.mean(axis=0), without its wrapper
        xc = x - xm  # centred: the sums below do not depend on where the frame's origin is
        shx = H @ xc  # (C, 3)
        det = n * shh - sh * sh
        ok = det > 1e-12 * np.maximum(shh, 1e-30) * n
        if not ok.any():
            return None
        det = np.where(ok, det, 1.0)
        c = n * shx / det[:, None]  # (C, 3)
        S = xm[None, :] - sh[:, None] * c / n
        # residual sum of squares of each candidate: |xc|² − c · Σ h xc
        rss = float(np.einsum("ij,ij->", xc, xc)) - np.einsum("cj,cj->c", c, shx)
        rss = np.where(ok, rss, np.inf)
        k = int(np.argmin(rss))
        s2 = max(float(rss[k]) / (3 * max(n - 2, 1)), NOISE_FLOOR ** 2)
        return c[k], S[k], s2 * n / det[k]

@functools.cache
def _onset_samples(n: int) -> np.ndarray:
    """The buffer indices tried as onsets with n samples (the same for every fit of n)."""
    return np.linspace(0, n - 3, min(n - 2, CANDIDATES)).astype(int)


def _powers(base: np.ndarray) -> np.ndarray:
    """The hinges base^p for p in POWERS, stacked (one array, no list of temporaries)."""
    c = len(base)
    out = np.empty((c * len(POWERS),) + base.shape[1:])
    for k, p in enumerate(POWERS):
        np.power(base, p, out=out[k * c:(k + 1) * c])
    return out


def fit_evidence(fit: tuple[np.ndarray, np.ndarray, float] | None,
                 objects: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """(cos of the fitted direction to each object, its log-likelihood per object (log
    softmax of κ cos), κ); all zero (no evidence) without a fit."""
    n = len(objects)
    if fit is None:
        return np.zeros(n), np.full(n, -np.log(n)), 0.0
    b, xm, var = fit  # direction, start, its variance
    u2 = float(b @ b)
    if u2 <= 0:
        return np.zeros(n), np.full(n, -np.log(n)), 0.0
    to = objects - xm
    dist = np.maximum(np.sqrt(np.add.reduce(to * to, axis=1)), 1e-6)
    cos = (to @ b) / (dist * np.sqrt(u2))
    snr2 = u2 / max(var, 1e-30)
    # the best of many hinge candidates fits some noise: only evidence beyond SELECT counts
    kappa = max(snr2 - SELECT, 0.0) / (1.0 + BOW * BOW * snr2)
    z = kappa * cos
    z = z - z.max()
    return cos, z - np.log(np.exp(z).sum()), kappa


class FittedKinematics(Kinematics):
    """Kinematics that also keeps a DirectionFit of the samples the filter accepted."""

    def __init__(self, params: FilterParams | None = None, window: float = WINDOW):
        self.direction = DirectionFit(window)
        super().__init__(params)

    def reset(self) -> None:
        super().reset()
        self.direction.reset()

    def update(self, t: float, x) -> None:
        super().update(t, x)
        f = self.filter
        if f.restarted:
            self.direction.reset()
        if f.t == t and f.rejects == 0:  # accepted (an outlier leaves rejects > 0)
            self.direction.add(t, x)
