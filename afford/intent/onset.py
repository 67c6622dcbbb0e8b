"""Motion onset and end of a recorded trial, including trials cut after the motion began.

`velocity.detect_onset` (the threshold rule, kept as it is: training uses it) returns the
first sample both when a trial starts with the hand at rest just before it moves and when
the recording was cut with the hand already moving. `trial_onset` tells the two apart and,
for a cut trial, estimates when the motion began from the speed profile:

- status `detected`: the threshold rule fires after the first sample (rest was recorded);
- status `first_sample`: it fires at the first sample, but the hand is nearly still there
  (smoothed speed < UNDER_WAY of the peak): the trial starts at its onset;
- status `estimated`: the hand is already moving at the first sample (>= UNDER_WAY of the
  peak speed). The rising flank of the speed profile is fitted with the minimum-jerk bell
  v/v_peak = 16 τ² (1 − τ)² (τ = (t − t0)/T, peak at τ = 1/2): each sample of the flank with
  0.2-0.8 of the peak speed gives T = (t_peak − t_k)/(1/2 − τ_k); the median T puts the
  onset at t_peak − T/2, before the first sample;
- status `unknown`: under way, and the flank gives no usable estimate (too few samples,
  or a duration outside 0.15-5 s): the first sample stands in for the onset, and says so;
- status `none`: the hand never moves (no onset at all); the first sample stands in.

The end of the motion is the first sample after the speed peak whose smoothed speed falls
below the onset threshold (None: the trial ends while the hand still moves). `path_before`
is the path length the fitted bell covers between the estimated onset and the first
sample [m] (0 otherwise), so fractions of the path can be counted from the true start.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afford.intent.velocity import OnsetRule, smoothed_speed

UNDER_WAY = 0.15  # smoothed speed at the first sample / peak above which the motion began before
FLANK = (0.2, 0.8)  # fractions of the peak speed whose samples date the bell
DURATION = (0.15, 5.0)  # [s] plausible reach durations for an estimate


@dataclass(frozen=True)
class TrialOnset:
    """Where a trial's motion starts and ends, and how that was found (module docstring)."""

    time: float  # [s] the onset used (the first sample when none is known)
    status: str  # detected | first_sample | estimated | unknown | none
    end: float | None  # [s] end of the motion; None: the trial ends before the hand stops
    first_speed: float  # smoothed speed at the first sample / the peak speed
    path_before: float = 0.0  # [m] estimated path travelled before the first sample

    @property
    def known(self) -> bool:
        return self.status in ("detected", "first_sample", "estimated")


def _bell_path(tau: float) -> float:
    """∫0^τ 16 s² (1 − s)² ds: the bell's path up to τ, in units of v_peak · T."""
    return 16.0 * (tau ** 3 / 3 - tau ** 4 / 2 + tau ** 5 / 5)


def trial_onset(t, x, rule: OnsetRule | None = None) -> TrialOnset:
    """The onset, its status and the motion's end for one trial (module docstring)."""
    rule = rule or OnsetRule()
    t = np.asarray(t, float)
    sp = smoothed_speed(t, x, rule.window)
    t0 = float(t[0])
    if len(sp) == 0:
        return TrialOnset(t0, "none", None, 0.0)
    k = int(np.argmax(sp))
    peak = float(sp[k])
    low = sp[sp < 0.2 * peak]
    noise = rule.noise_factor * float(np.median(low)) if len(low) >= 5 else 0.0
    thr = max(rule.fraction * peak, rule.floor, noise)
    if peak < thr:
        return TrialOnset(t0, "none", None, 0.0)
    after = np.nonzero(sp[k:] < thr)[0]
    end = float(t[k + int(after[0])]) if len(after) else None
    below = np.nonzero(sp[:k + 1] < thr)[0]
    first_speed = float(sp[0]) / peak
    if len(below):
        return TrialOnset(float(t[int(below[-1]) + 1]), "detected", end, first_speed)
    if first_speed < UNDER_WAY:
        return TrialOnset(t0, "first_sample", end, first_speed)
    # under way at the first sample: date the bell from its rising flank
    r = sp[:k + 1] / peak
    use = (r >= FLANK[0]) & (r <= FLANK[1])
    if int(use.sum()) >= 2:
        tau = (1.0 - np.sqrt(1.0 - np.sqrt(r[use]))) / 2.0
        T = float(np.median((t[k] - t[:k + 1][use]) / (0.5 - tau)))
        onset = float(t[k]) - T / 2.0
        if DURATION[0] <= T <= DURATION[1] and onset <= t0:
            tau0 = (t0 - onset) / T
            return TrialOnset(onset, "estimated", end, first_speed, peak * T * _bell_path(tau0))
    return TrialOnset(t0, "unknown", end, first_speed)
