"""Hand position and velocity from noisy tracking, and motion onset.

`HandFilter` is a constant-velocity Kalman filter (one 2x2 covariance shared by the three
axes, which see the same noise), run on every sample whatever the rate:

- the measurement variance of a sample is scaled by the time it covers, R = σ² · (1/rate) / Δt,
  so ten 300 Hz samples weigh what one 30 Hz sample does and the filter's bandwidth (and lag)
  does not depend on the sampling rate;
- an outlier gate rejects a sample whose innovation exceeds `gate` standard deviations
  (Kinect joints jump by centimetres now and then); after `max_rejects` rejections in a row
  the filter re-acquires at the measurement (the hand really is elsewhere);
- a gap longer than `max_gap` restarts the filter.

Its lag, for a hand accelerating steadily, is `velocity_lag()` [s] (0.033 s with the
defaults at 30 Hz, 0.041 s at 100 Hz): the velocity estimate is the true velocity of that long ago.

`detect_onset` is the offline rule the evaluation uses to find when a trial's motion starts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class FilterParams:
    """Tuning of `HandFilter`.

    Attributes:
        rate: reference sampling rate at which a sample has variance sigma² [Hz].
        sigma: per-axis measurement noise assumed [m] (Kinect joints: 3-10 mm).
        accel_psd: spectral density of the white acceleration driving the model [m²/s³];
            larger follows faster but passes more noise.
        gate: outlier gate on the innovation [standard deviations of the 3-D innovation].
        max_rejects: consecutive rejected samples after which the filter re-acquires.
        max_gap: a gap between samples longer than this restarts the filter [s].
    """

    rate: float = 30.0
    sigma: float = 0.008
    accel_psd: float = 2.0
    gate: float = 4.0
    max_rejects: int = 3
    max_gap: float = 0.5

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


# What a model file's filter may hold: (lowest, highest, lowest allowed). Far beyond any
# tracker, and small enough that squares and products stay finite (1e308 overflows them).
FILTER_RANGES: dict[str, tuple[float, float, bool]] = {
    "rate": (0.0, 1e4, False),  # [Hz]; 0 would divide by zero
    "sigma": (0.0, 10.0, True),  # [m]
    "accel_psd": (0.0, 1e6, True),  # [m²/s³]
    "gate": (0.0, 1e3, True),  # [standard deviations]
    "max_rejects": (0.0, 1e6, True),
    "max_gap": (0.0, 1e6, True),  # [s]
}


class HandFilter:
    """Causal position/velocity estimate of the hand from samples (t [s], x [m])."""

    def __init__(self, params: FilterParams | None = None):
        self.p = params or FilterParams()
        self.reset()

    def reset(self) -> None:
        self.t: float | None = None
        self.pos = [0.0, 0.0, 0.0]
        self.vel = [0.0, 0.0, 0.0]
        self._P = [0.0, 0.0, 0.0]  # p00, p01, p11 (shared by the axes)
        self.rejects = 0
        self.restarted = False  # the last update (re)started the filter

    def _start(self, t: float, x) -> None:
        self.t = t
        self.pos = [float(x[0]), float(x[1]), float(x[2])]
        self.vel = [0.0, 0.0, 0.0]
        s2 = self.p.sigma ** 2
        self._P = [s2, 0.0, 0.25]  # velocity unknown: σ 0.5 m/s
        self.rejects = 0
        self.restarted = True

    def update(self, t: float, x) -> None:
        """Take one sample: time [s] (increasing) and position [m]; a non-finite one is
        ignored (a tracking gap), so it can never poison the state."""
        self.restarted = False
        if not (math.isfinite(t) and math.isfinite(x[0]) and math.isfinite(x[1]) and math.isfinite(x[2])):
            return
        if self.t is None or t - self.t > self.p.max_gap or t < self.t:
            self._start(t, x)
            return
        dt = t - self.t
        if dt <= 0.0:
            return
        q = self.p.accel_psd
        p00, p01, p11 = self._P
        # predict (constant velocity, white acceleration)
        p00 = p00 + 2 * dt * p01 + dt * dt * p11 + q * dt ** 3 / 3
        p01 = p01 + dt * p11 + q * dt * dt / 2
        p11 = p11 + q * dt
        pos = [self.pos[i] + dt * self.vel[i] for i in range(3)]
        self.t = t
        r = self.p.sigma ** 2 / (self.p.rate * dt)
        s = p00 + r
        y = [float(x[i]) - pos[i] for i in range(3)]
        m2 = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]) / s
        if m2 > self.p.gate ** 2:  # χ²(3) tail ≈ 0.1 % for gate 4
            self.rejects += 1
            if self.rejects <= self.p.max_rejects:
                self.pos, self._P = pos, [p00, p01, p11]
                return
            self.rejects = 0
            self.pos = [float(x[0]), float(x[1]), float(x[2])]
            self._P = [r, p01, p11]
            return
        self.rejects = 0
        k0, k1 = p00 / s, p01 / s
        self.pos = [pos[i] + k0 * y[i] for i in range(3)]
        self.vel = [self.vel[i] + k1 * y[i] for i in range(3)]
        self._P = [(1 - k0) * p00, (1 - k0) * p01, p11 - k1 * p01]

    @property
    def speed(self) -> float:
        return math.sqrt(self.vel[0] ** 2 + self.vel[1] ** 2 + self.vel[2] ** 2)


def velocity_lag(params: FilterParams | None = None, rate: float | None = None) -> float:
    """The filter's steady-state velocity lag under constant acceleration [s].

    Feeds x = a t²/2 (noise-free) at `rate` [Hz] (default: the filter's reference rate) and
    returns (a t − v̂) / a once settled: the estimate is the true velocity of that long ago.
    """
    p = params or FilterParams()
    f = HandFilter(p)
    rate = rate or p.rate
    a, n = 1.0, int(round(3.0 * rate))
    for k in range(n + 1):
        t = k / rate
        f.update(t, (0.5 * a * t * t, 0.0, 0.0))
    return (a * (n / rate) - f.vel[0]) / a


def smoothed_speed(t: np.ndarray, x: np.ndarray, window: float = 0.3) -> np.ndarray:
    """Offline (centred, zero-lag) speed of a trial [m/s], robust to isolated outliers.

    A three-sample running median removes jumps, then a centred least-squares line over
    `window` gives the velocity at each sample.
    """
    t = np.asarray(t, float)
    x = np.asarray(x, float)
    m = len(t)
    h = window / 2
    lo = np.searchsorted(t, t - h, side="left")
    hi = np.searchsorted(t, t + h, side="right")
    # a three-sample running median removes isolated jumps (whatever the gaps)
    med = x.copy()
    if m >= 3:
        med[1:-1] = np.median(np.stack([x[:-2], x[1:-1], x[2:]]), axis=0)
    # every window as a row of a padded (m, w) index table; `pad` marks the unused cells
    w = int((hi - lo).max())
    idx = lo[:, None] + np.arange(w)
    pad = idx >= hi[:, None]
    idx = np.minimum(idx, m - 1)
    mw = med[idx]
    tw = np.where(pad, np.nan, t[idx])
    tc = tw - np.nanmean(tw, axis=1, keepdims=True)
    tc = np.where(pad, 0.0, tc)
    den = np.einsum("ij,ij->i", tc, tc)
    mw = np.where(pad[:, :, None], 0.0, mw)
    v = np.einsum("ij,ijk->ik", tc, mw) / np.where(den > 0, den, 1.0)[:, None]
    v[den <= 0] = 0.0
    return np.sqrt(np.einsum("ij,ij->i", v, v))


@dataclass(frozen=True)
class OnsetRule:
    """Onset: the start of the last stretch, up to the speed peak, above a threshold.

    threshold = max(fraction x peak speed, floor, noise_factor x the median smoothed speed of
    the samples slower than 20 % of the peak, i.e. the noise as this trial shows it); the
    onset is the earliest sample from which the smoothed speed stays at or above the
    threshold until the sample of peak speed.
    """

    fraction: float = 0.05  # 5 % of peak speed, the usual kinematic onset criterion
    floor: float = 0.05  # [m/s] above most of the smoothed speed's noise at rest (σ 10 mm, 30 Hz)
    window: float = 0.3  # [s] of the offline smoother
    noise_factor: float = 2.0  # x the median smoothed speed among slow samples (< 20 % peak)


def detect_onset(t, x, rule: OnsetRule | None = None) -> float | None:
    """The time at which the trial's motion starts [s], or None when the hand never moves.

    Offline (it sees the whole trial) and used only to evaluate: the predictors never see it.
    """
    rule = rule or OnsetRule()
    t = np.asarray(t, float)
    sp = smoothed_speed(t, x, rule.window)
    if len(sp) == 0:
        return None
    k = int(np.argmax(sp))
    low = sp[sp < 0.2 * sp[k]]  # rest and the slow ends of the reach: the noise shows there
    noise = rule.noise_factor * float(np.median(low)) if len(low) >= 5 else 0.0
    thr = max(rule.fraction * sp[k], rule.floor, noise)
    if sp[k] < thr:
        return None
    below = np.nonzero(sp[:k + 1] < thr)[0]
    first = int(below[-1]) + 1 if len(below) else 0
    return float(t[first])
