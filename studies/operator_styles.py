"""Simulated operator styles: people who reach differently, for leave-one-style-out tests.

A style is an operator (operator.OperatorParams: duration, curvature, corrections, noise,
rate) plus what that module's minimum-jerk reach lacks:

- speed profile: the reach's progress is time-warped, τ → τ^p, so the speed peaks early
  (p < 1, the long deceleration of reach-to-grasp, MacKenzie et al. 1987) or late (p > 1);
- pauses: with probability `pause_rate` the hand slows to `pause_depth` of its speed
  (1: a full stop) for `pause` seconds, centred at a progress drawn from `pause_at`
  (a hesitation mid-reach);
- start in motion: with probability `cut_rate` the recording starts only once the true
  speed has reached `cut_speed` of its peak (trials cut at the start of motion, as in the
  Kinect data of issue 13, which started at 25-29 % of peak speed); the clock then starts
  at 0 at the first kept sample, and `meta.onset` is negative.

No style is "the" human; together they span what a learned model must not memorise
(NOTEBOOK.md, "Operator styles"). The sampling rates span 15-60 Hz.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from afford.intent.dataset import Trial
from afford.intent.layouts import SPACES, Space, reach_tasks
from afford.intent.operator import OperatorParams, Reach, observe, plan_reach
from afford.intent.velocity import smoothed_speed

Range = tuple[float, float]
GRID = 0.002  # [s] resolution of the time warp


@dataclass(frozen=True)
class Style:
    """An operator style: its OperatorParams and the module docstring's extras."""

    params: OperatorParams
    speed_skew: Range = (1.0, 1.0)  # exponent p of the progress warp τ^p
    pause_rate: float = 0.0
    pause: Range = (0.1, 0.3)  # [s]
    pause_at: Range = (0.2, 0.6)  # progress (fraction of the reach's time) of the pause's centre
    pause_depth: Range = (0.7, 1.0)
    cut_rate: float = 0.0
    cut_speed: Range = (0.2, 0.35)
    note: str = field(default="", compare=False)


STYLES: dict[str, Style] = {
    "smooth": Style(OperatorParams(sigma=(0.003, 0.008)),
                    note="symmetric minimum jerk, 5-15 % bow, from rest, 30 Hz"),
    "quick": Style(OperatorParams(duration=(0.45, 0.8), bow=(0.1, 0.25), bow_skew=(0.6, 1.0),
                                  sigma=(0.008, 0.015), noise_corr=0.5, outlier_rate=0.02,
                                  rate=60.0, submovement=0.3, hold=(0.1, 0.3)),
                   speed_skew=(0.65, 0.9),
                   note="fast, strongly curved, early speed peak, noisy correlated tracking, 60 Hz"),
    "hesitant": Style(OperatorParams(duration=(1.0, 2.0), bow=(0.0, 0.1), rest=(0.1, 0.5),
                                     sigma=(0.004, 0.01), rate=15.0, dropout_rate=0.0),
                      speed_skew=(1.0, 1.3), pause_rate=0.6,
                      note="slow, straight, late speed peak, pauses mid-reach in 60 %, 15 Hz"),
    "cut": Style(OperatorParams(duration=(0.6, 1.2), bow=(0.05, 0.2), bow_skew=(0.8, 1.4),
                                sigma=(0.005, 0.012), noise_corr=0.3, rate=20.0),
                 speed_skew=(0.7, 1.0), cut_rate=0.8,
                 note="recordings cut once the hand moves (80 %), early speed peak, 20 Hz"),
    "sloppy": Style(OperatorParams(duration=(0.7, 1.4), bow=(0.15, 0.3), bow_skew=(0.6, 1.6),
                                   submovement=0.5, undershoot=(0.05, 0.15), aim_error=0.02,
                                   sigma=(0.002, 0.006), rate=45.0),
                    pause_rate=0.2, pause_depth=(0.4, 0.8),
                    note="very curved paths, many corrections, slowing mid-reach, 45 Hz"),
}


class StyledReach:
    """A Reach whose progress is time-warped (speed profile, pauses); same interface."""

    def __init__(self, base: Reach, power: float, pause: tuple[float, float, float] | None):
        self.base = base
        T = base.duration
        motion = max(T, base.sub_start + base.sub_duration)  # nominal seconds of motion
        span = motion * 3.0 + (pause[1] if pause else 0.0) + 1.0
        u = np.arange(0.0, span, GRID)
        rate = np.ones_like(u)  # nominal seconds per real second
        if pause is not None:
            centre, length, depth = pause
            z = np.clip((u - centre) / length, -0.5, 0.5)
            rate = rate - depth * np.cos(np.pi * z) ** 2 * (np.abs(u - centre) < length / 2)
            rate = np.maximum(rate, 0.02)  # a full stop still ends (slowly) after its length
        nominal = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * GRID)])
        # warp the primary movement's progress: τ -> τ^p over its duration T
        tau = np.clip(nominal / T, 0.0, 1.0)
        warped = np.where(nominal < T, T * tau ** power, nominal)
        self._u, self._nominal = u, warped
        done = np.nonzero(nominal >= motion)[0]
        real_motion = float(u[done[0]]) if len(done) else float(u[-1])
        self.onset = base.onset
        self.duration = real_motion
        self.end = base.end + (real_motion - motion)

    def position(self, t) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t, float))
        rel = np.interp(t - self.base.onset, self._u, self._nominal, left=0.0)
        rel = np.where(t < self.base.onset, t - self.base.onset, rel)
        return self.base.position(self.base.onset + rel)


def _draw(rng: np.random.Generator, r: Range) -> float:
    return float(rng.uniform(*r))


def styled_reach(rng: np.random.Generator, start, goal, style: Style) -> StyledReach:
    base = plan_reach(rng, start, goal, style.params)
    power = _draw(rng, style.speed_skew)
    pause = None
    if rng.uniform() < style.pause_rate:
        pause = (_draw(rng, style.pause_at) * base.duration, _draw(rng, style.pause),
                 _draw(rng, style.pause_depth))
    return StyledReach(base, power, pause)


def _cut(t, x, reach: StyledReach, latency: float, speed: float):
    """Drop the samples before the true speed first reaches `speed` of its peak."""
    g = np.arange(reach.onset, reach.onset + reach.duration + GRID, GRID)
    v = np.linalg.norm(np.diff(reach.position(g), axis=0), axis=1) / GRID
    if len(v) == 0 or v.max() <= 0:
        return t, x, 0.0
    t_cut = float(g[int(np.argmax(v >= speed * v.max()))]) + latency
    keep = t >= t_cut
    if keep.sum() < 2:
        return t, x, 0.0
    t0 = float(t[keep][0])
    return t[keep] - t0, x[keep], t0


def simulate_style(style: Style | str, layouts: int, trials: int, seed: int, n_objects=(2, 6),
                   space: Space | str = "default", hard: float = 0.2, truth: bool = False) -> list[Trial]:
    """`layouts` x `trials` reaches of one style, as layouts.simulate_trials makes them.

    With `truth`, each trial's meta also keeps the hand's true start (`start` [m]), which
    no model may use: the style oracle (style_oracle.py) is given it. The draws, and so
    the trials, are the same either way."""
    st = STYLES[style] if isinstance(style, str) else style
    sp = SPACES[space] if isinstance(space, str) else space
    op = st.params
    rng = np.random.default_rng(seed)
    out = []
    for li, lay, i, start, goal in reach_tasks(rng, layouts, trials, n_objects, hard, sp, op):
        reach = styled_reach(rng, start, goal, st)
        t, x, info = observe(rng, reach, op)  # type: ignore[arg-type]  # duck-typed Reach
        shift = 0.0
        if rng.uniform() < st.cut_rate:
            t, x, shift = _cut(t, x, reach, info["latency"], _draw(rng, st.cut_speed))
        meta = {"layout": li, "onset": round(reach.onset + info["latency"] - shift, 4),
                "duration": round(reach.duration, 4), "sigma": round(info["sigma"], 5),
                "style": style if isinstance(style, str) else "", "cut": shift > 0}
        if truth:
            meta["start"] = [float(c) for c in start]
        out.append(Trial(lay.names[i], lay.names, lay.objects.copy(), t, x, meta))
    return out


def _slow_down(rng: np.random.Generator, t: np.ndarray, x: np.ndarray):
    """The trial with the hand slowed by 70-100 % for 0.1-0.3 s somewhere in 20-60 % of its
    motion: the recorded path re-timed (a smooth dip of the time rate), resampled at the
    trial's own rate by linear interpolation."""
    sp = smoothed_speed(t, x)
    moving: np.ndarray | list[int] = np.nonzero(sp >= 0.2 * sp.max())[0] if len(sp) and sp.max() > 0 else []
    if len(moving) < 2:
        return t, x
    t_a, t_b = float(t[moving[0]]), float(t[moving[-1]])
    centre = t_a + rng.uniform(0.2, 0.6) * (t_b - t_a)
    length, depth = rng.uniform(0.1, 0.3), rng.uniform(0.7, 1.0)
    dt = float(np.median(np.diff(t)))
    real = np.arange(float(t[0]), float(t[-1]) + length + dt, dt)
    z = np.clip((real - centre) / length, -0.5, 0.5)
    rate = 1.0 - depth * np.cos(np.pi * z) ** 2 * (np.abs(real - centre) < length / 2)
    rate = np.maximum(rate, 0.02)
    nominal = float(t[0]) + np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * dt)])
    keep = nominal <= float(t[-1])
    real, nominal = real[keep], nominal[keep]
    xs = np.stack([np.interp(nominal, t, x[:, i]) for i in range(3)], axis=1)
    return real - real[0], xs


def augment(trials: list[Trial], seed: int, cut: float = 0.25, decimate: float = 0.25,
            slow: float = 0.25) -> list[Trial]:
    """Training copies that no single person teaches: a fraction `slow` of the trials with a
    hesitation inserted (_slow_down: stopping is not arriving), a fraction `cut` cut once
    the (offline smoothed) speed reaches 15-35 % of its peak, as if the recording started
    with the hand under way, and a fraction `decimate` at half their sampling rate (those
    above 25 Hz). The originals are replaced, so training takes about as long."""
    rng = np.random.default_rng(seed)
    out = []
    for tr in trials:
        t, x = tr.t, tr.x
        if rng.uniform() < slow:
            t, x = _slow_down(rng, t, x)
        if rng.uniform() < decimate and len(t) > 4 and 1.0 / float(np.median(np.diff(t))) > 25.0:
            t, x = t[::2], x[::2]
        if rng.uniform() < cut:
            sp = smoothed_speed(t, x)
            k = int(np.argmax(sp))
            first = int(np.argmax(sp[:k + 1] >= rng.uniform(0.15, 0.35) * sp[k])) if k > 0 else 0
            if len(t) - first >= 4:
                shift = float(t[first])
                t, x = t[first:] - shift, x[first:]
        if t is not tr.t:  # the true onset no longer holds in the new clock: dropped
            meta = {k: v for k, v in tr.meta.items() if k != "onset"}
            meta["augmented"] = True
            tr = Trial(tr.target, tr.names, tr.objects, np.array(t), np.array(x), meta, tr.source)
        out.append(tr)
    return out
