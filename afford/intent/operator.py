"""The simulated operator: reaches of a human hand as a Kinect-like tracker reports them.

Shared with the experiment: `plan_reach` gives the hand's true path (a `Reach`, evaluated
with `Reach.position(t)`), `observe` turns a true path into tracked samples. Every number
is given with its source ("brief" marks a figure taken from the project's brief of the
intention model, which itself quotes the literature); docs/intent.md discusses them.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

Range = tuple[float, float]


@dataclass(frozen=True)
class OperatorParams:
    """Ranges from which each reach draws its parameters uniformly.

    Attributes:
        duration: reach duration T [s]. Brief: 0.7-1.5 s for 0.25-0.45 m reaches.
        bow: peak lateral deviation of the path / reach distance. Brief, "as measured on real
            reaches": 5-15 % (Flash & Hogan 1985 and Wolpert et al. 1994 report gently
            curved, not straight, hand paths).
        bow_skew: exponent γ warping where the bow peaks (1: mid-path; <1 early; >1 late).
        rest: rest before onset [s]. Brief: 0-0.3 s.
        hold: rest at the goal after the reach [s] (so the trial shows the stop).
        submovement: probability of a corrective sub-movement (Meyer et al. 1988: primary
            movements often undershoot and are corrected by a second, overlapping one).
        undershoot: primary sub-movement's undershoot / distance (Elliott et al. 2001:
            primary movements typically fall a few % to ~10 % short).
        aim_error: per-axis scatter of the primary aim [m] (endpoint scatter ~1 cm, van
            Beers et al. 2004, for reaches of this size).
        endpoint: per-axis scatter of the final hand position about the goal [m].
        approach_height: the hand stops this far above the object's point [m] (a grasp from
            above; the object's position is its base).
        sigma: tracking noise per axis [m]. Brief: Kinect skeleton joints 3-10 mm
            (Obdržálek et al. 2012; Wang et al. 2015).
        noise_corr: lag-one correlation of the tracking noise (the skeleton fitter smooths).
        outlier_rate: probability per sample of a jump; outlier_size its size [m]. Brief:
            rare 3-10 cm outliers (joint mis-fits).
        dropout_rate: probability per sample that tracking is lost; dropout_len frames lost.
        rate: tracking rate [Hz] (Kinect: 30 Hz); jitter its timestamp noise [s].
        latency: tracking latency [s]. Brief: 50-150 ms (Livingston et al. 2012 measured
            Kinect skeleton latency of this order).
        tremor_freq, tremor_amp: physiological tremor [Hz], [m]. Brief: 8-12 Hz, ~0.1 mm
            (Elble & Koller 1990).
    """

    duration: Range = (0.7, 1.5)
    bow: Range = (0.05, 0.15)
    bow_skew: Range = (1.0, 1.0)
    rest: Range = (0.0, 0.3)
    hold: Range = (0.2, 0.5)
    submovement: float = 0.15
    undershoot: Range = (0.03, 0.10)
    aim_error: float = 0.01
    endpoint: float = 0.005
    approach_height: Range = (0.0, 0.04)
    sigma: Range = (0.003, 0.010)
    noise_corr: float = 0.0
    outlier_rate: float = 0.01
    outlier_size: Range = (0.03, 0.10)
    dropout_rate: float = 0.01
    dropout_len: tuple[int, int] = (1, 6)
    rate: float = 30.0
    jitter: float = 0.001
    latency: Range = (0.05, 0.15)
    tremor_freq: Range = (8.0, 12.0)
    tremor_amp: float = 0.0001


# "other": a different operator for cross-operator tests: faster, more curved (and with the
# bow peaking early or late), noisier and correlated noise, more corrections, 50 Hz tracking.
OPERATORS = {
    "default": OperatorParams(),
    "other": OperatorParams(duration=(0.5, 0.9), bow=(0.10, 0.25), bow_skew=(0.6, 1.6),
                            submovement=0.4, sigma=(0.008, 0.015), noise_corr=0.5,
                            outlier_rate=0.02, rate=50.0, hold=(0.1, 0.4)),
    # "broad": wide ranges around both, tracked at 100 Hz, for training the shipped model
    # (domain randomisation: people and trackers unlike either preset).
    "broad": OperatorParams(duration=(0.5, 2.0), bow=(0.0, 0.25), bow_skew=(0.6, 1.6),
                            rest=(0.0, 0.5), submovement=0.3, sigma=(0.001, 0.015),
                            noise_corr=0.3, outlier_rate=0.015, rate=100.0),
}


def min_jerk(tau: np.ndarray) -> np.ndarray:
    """Minimum-jerk position profile s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ clipped to [0, 1]
    (Flash & Hogan 1985; its peak speed is 1.875 D/T at τ = 1/2)."""
    tau = np.clip(tau, 0.0, 1.0)
    return tau ** 3 * (10.0 + tau * (-15.0 + 6.0 * tau))


def reach_path(s: np.ndarray, skew: float | np.ndarray, start: np.ndarray, aim: np.ndarray, bow: np.ndarray,
               correction: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """The hand at primary progress s (..., N): the straight line from start to aim, the
    bow 4 s^γ(1 − s^γ) (peaking where s^γ = 1/2) and, given (s2, goal), the correction's
    progress s2 from aim to goal. Vectors broadcast against s[..., None]."""
    sw = np.clip(s, 1e-12, 1.0) ** skew
    lateral = 4.0 * sw * (1.0 - sw)
    x = start + s[..., None] * (aim - start) + lateral[..., None] * bow
    if correction is not None:
        s2, goal = correction
        x = x + s2[..., None] * (goal - aim)
    return x


@dataclass(frozen=True)
class Reach:
    """A planned reach from `start` to `goal`, starting at `onset` [s] (true time)."""

    start: np.ndarray
    goal: np.ndarray
    onset: float
    duration: float
    bow: np.ndarray  # lateral offset vector at the bow's peak [m]
    skew: float
    aim: np.ndarray  # where the primary sub-movement ends (== goal without a correction)
    sub_start: float = 0.0  # [s] after onset when the correction starts
    sub_duration: float = 0.0
    end: float = field(default=0.0)  # [s] true time at which the trial ends

    def position(self, t) -> np.ndarray:
        """The true hand position at times t [s], shape (len(t), 3) [m]."""
        t = np.atleast_1d(np.asarray(t, float))
        s = min_jerk((t - self.onset) / self.duration)
        correction = None
        if self.sub_duration > 0.0:
            correction = (min_jerk((t - self.onset - self.sub_start) / self.sub_duration), self.goal)
        return reach_path(s, self.skew, self.start, self.aim, self.bow, correction)


def plan_reach(rng: np.random.Generator, start, goal, params: OperatorParams,
               onset: float | None = None) -> Reach:
    """Draw one reach's parameters from `params` and plan it."""
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    u = lambda r: float(rng.uniform(*r))  # noqa: E731
    onset = u(params.rest) if onset is None else onset
    T = u(params.duration)
    delta = goal - start
    dist = float(np.linalg.norm(delta))
    axis = delta / max(dist, 1e-9)
    e1 = np.cross(axis, [0.0, 0.0, 1.0])
    if np.linalg.norm(e1) < 1e-6:
        e1 = np.cross(axis, [1.0, 0.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    phi = rng.uniform(0.0, 2 * np.pi)  # the bow's direction about the line: any
    bow = u(params.bow) * dist * (np.cos(phi) * e1 + np.sin(phi) * e2)
    skew = u(params.bow_skew)
    aim, sub_start, sub_T = goal, 0.0, 0.0
    if rng.uniform() < params.submovement:
        aim = goal - u(params.undershoot) * delta + rng.normal(0.0, params.aim_error, 3)
        sub_T = float(rng.uniform(0.25, 0.4))  # short corrections (Meyer et al. 1988)
        sub_start = T * float(rng.uniform(0.7, 0.9))  # overlapping the primary's end
    end_motion = max(T, sub_start + sub_T)
    end = onset + end_motion + u(params.hold)
    return Reach(start, goal, onset, T, bow, skew, aim, sub_start, sub_T, end)


def observe(rng: np.random.Generator, reach: Reach, params: OperatorParams):
    """Track a reach: samples (t [s], x [m]) with latency, tremor, noise, outliers, dropouts.

    The tracker's clock starts at 0; sample k reports the hand as it was `latency` earlier.
    """
    u = lambda r: float(rng.uniform(*r))  # noqa: E731
    latency = u(params.latency)
    n = int(np.floor((reach.end + latency) * params.rate)) + 1
    t = np.arange(n) / params.rate + rng.normal(0.0, params.jitter, n)
    t[0] = 0.0
    t = np.maximum.accumulate(t)
    t = t + np.arange(n) * 1e-6  # strictly increasing even with jitter
    x = reach.position(t - latency)
    f = rng.uniform(*params.tremor_freq, size=3)
    x = x + params.tremor_amp * np.sin(2 * np.pi * np.outer(t, f) + rng.uniform(0, 2 * np.pi, 3))
    sigma = u(params.sigma)
    e = rng.normal(0.0, sigma, (n, 3))
    rho = params.noise_corr
    for k in range(1, n):  # AR(1) with the same marginal σ
        e[k] = rho * e[k - 1] + np.sqrt(1 - rho * rho) * e[k]
    x = x + e
    jumps = rng.uniform(size=n) < params.outlier_rate
    for k in np.nonzero(jumps)[0]:  # type: ignore[assignment]  # k: an index, int above
        d = rng.normal(size=3)
        x[k] += u(params.outlier_size) * d / np.linalg.norm(d)
    keep = np.ones(n, bool)
    for k in np.nonzero(rng.uniform(size=n) < params.dropout_rate)[0]:  # type: ignore[assignment]
        keep[k:k + int(rng.integers(params.dropout_len[0], params.dropout_len[1] + 1))] = False
    keep[0] = keep[-1] = True
    return t[keep], x[keep], {"latency": latency, "sigma": sigma}


def with_ranges(params: OperatorParams, **changes) -> OperatorParams:
    """A copy of params with some fields changed (a thin alias of dataclasses.replace)."""
    return replace(params, **changes)
