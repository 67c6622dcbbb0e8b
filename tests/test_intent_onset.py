"""Onset of cut trials, horizons at fractions of the reach, and paired comparisons."""

import numpy as np
import pytest
from scipy.stats import binom

from afford.intent.dataset import Trial
from afford.intent.evaluate import FRACTIONS, TIMES, horizons, score_trials, summarise
from afford.intent.onset import trial_onset
from afford.intent.operator import min_jerk
from afford.intent.paired import mcnemar


def _reach(rate=30.0, rest=0.5, T=1.0, D=0.3, cut=None, noise=0.0, seed=0):
    """A straight minimum-jerk reach along x; `cut`: drop the samples before this time."""
    t = np.arange(0.0, rest + T + 0.5, 1.0 / rate)
    x = np.zeros((len(t), 3))
    x[:, 0] = D * min_jerk((t - rest) / T)
    x += np.random.default_rng(seed).normal(0.0, noise, x.shape)
    if cut is not None:
        keep = t >= cut
        t, x = t[keep] - t[keep][0], x[keep]
    return t, x


def test_rest_before_motion_is_detected_after_the_first_sample():
    t, x = _reach()
    on = trial_onset(t, x)
    assert on.status == "detected" and 0.5 < on.time < 0.75
    assert on.end is not None and 1.3 < on.end < 1.6


def test_cut_trial_is_under_way_and_its_onset_estimated_before_the_first_sample():
    # cut at 0.25 s into a 1 s reach: the hand moves at about 40 % of its peak speed
    t, x = _reach(rate=20.0, cut=0.75, noise=0.002)
    on = trial_onset(t, x)
    assert on.status == "estimated" and on.first_speed > 0.15
    true_onset = 0.5 - 0.75  # in the cut trial's clock
    assert abs(on.time - true_onset) < 0.1
    # the bell's path before the first sample: the true one is D * s(0.25)
    assert on.path_before == pytest.approx(0.3 * float(min_jerk(np.array([0.25]))[0]), abs=0.02)


def test_trial_starting_from_rest_at_its_first_sample_is_not_called_under_way():
    t, x = _reach(rest=0.0)
    on = trial_onset(t, x)
    assert on.status in ("first_sample", "detected") and on.time <= 0.1


def test_still_hand_has_no_onset():
    t = np.arange(0, 2, 1 / 30)
    on = trial_onset(t, np.zeros((len(t), 3)))
    assert on.status == "none" and not on.known


class _Oracle:
    """Right from the sample at index `k` on: shows which sample each horizon scores."""

    kind = "oracle"

    def __init__(self, k):
        self.k = k

    def predict_trial(self, tr):
        P = np.zeros((len(tr.t), len(tr.names)))
        P[:, 1 - tr.label] = 1.0
        P[self.k:] = 0.0
        P[self.k:, tr.label] = 1.0
        return P


def _trial(t, x):
    return Trial("a", ("a", "b"), np.array([[0.3, 0, 0], [0, 0.3, 0]]), t, x)


def test_horizons_never_use_a_sample_after_them():
    t, x = _reach(rate=30.0)
    tr = _trial(t, x)
    on = trial_onset(t, x)
    h = horizons(tr, on, FRACTIONS)
    end = on.end
    for f, k in zip(FRACTIONS, h.time):
        assert t[k] <= on.time + f * (end - on.time) + 1e-9 < t[k + 1]
    for s, k in zip(TIMES, h.seconds):
        assert t[k] <= on.time + s + 1e-9
    assert list(h.path) == sorted(h.path) and not any(h.short)


def test_short_trials_and_cut_trials_are_counted():
    t, x = _reach(T=0.6, rest=0.3)
    short = _trial(t[t < 1.0], x[t < 1.0])  # ends before onset + 1.0 s
    tc, xc = _reach(rate=20.0, cut=0.6, noise=0.001)
    cut = _trial(tc, xc)
    r = summarise(score_trials(_Oracle(0), [short, cut]))
    assert r["short_trials"]["1.0"] >= 1 and r["onset"]["estimated"] == 1
    assert r["onset_at_first_sample"] == 1 and r["accuracy_at"]["0.25"] == 1.0
    assert set(r["accuracy_at_fraction"]) == {"time", "path"}
    assert set(r["accuracy_at_fraction"]["time"]) == {"0.1", "0.25", "0.5", "0.75"}
    assert {"accuracy", "accuracy_at", "confusion"} <= set(r)


def test_exact_mcnemar_is_the_binomial_test_of_the_discordant_trials():
    a = np.array([1] * 10 + [1] * 7 + [0] * 1 + [0] * 2, bool)
    b = np.array([1] * 10 + [0] * 7 + [1] * 1 + [0] * 2, bool)
    r = mcnemar(a, b)
    assert (r["a_only"], r["b_only"], r["both"], r["neither"]) == (7, 1, 10, 2)
    assert r["p"] == pytest.approx(2 * binom.cdf(1, 8, 0.5))
    assert r["diff"] == pytest.approx(0.3) and r["diff_ci"][0] < 0.3 < r["diff_ci"][1]
    assert mcnemar(a, a)["p"] == 1.0
