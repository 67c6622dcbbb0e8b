"""The statistics of the report: paired tests on task time, effect sizes, intervals.

Pairs: trial i with and without the fixture used the same random draws (common random
numbers), so the differences d_i = time_without − time_with are paired. A failure counts
with the time limit as its time (a conservative choice: the true time is longer).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

from afford.intent.evaluate import wilson
from afford.intent.paired import mcnemar

BOOT = 10_000  # bootstrap resamples


def describe(values) -> dict:
    v = np.asarray(values, float)
    return {"mean": float(v.mean()), "median": float(np.median(v)), "sd": float(v.std(ddof=1)) if len(v) > 1 else 0.0,
            "min": float(v.min()), "max": float(v.max()), "values": [float(x) for x in v]}


def paired(without, with_, seed: int = 0) -> dict:
    """Paired comparison of two equally long samples (without − with).

    Returns: the mean difference with its t and bootstrap 95 % intervals, the ratio of the
    means with its bootstrap interval, the Wilcoxon signed-rank test and its rank-biserial
    correlation, the paired t-test and Cohen's d_z.
    """
    a, b = np.asarray(without, float), np.asarray(with_, float)
    d = a - b
    n = len(d)
    out: dict = {"n": n, "mean_difference": float(d.mean()), "median_difference": float(np.median(d))}
    if n < 2:
        return out
    sd = float(d.std(ddof=1))
    half = float(stats.t.ppf(0.975, n - 1)) * sd / math.sqrt(n)
    out["t_interval"] = [float(d.mean() - half), float(d.mean() + half)]
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, n, size=(BOOT, n))
    boot_d = d[idx].mean(axis=1)
    out["bootstrap_interval"] = [float(np.percentile(boot_d, 2.5)), float(np.percentile(boot_d, 97.5))]
    ratio = a[idx].mean(axis=1) / np.maximum(b[idx].mean(axis=1), 1e-12)
    out["ratio_of_means"] = float(a.mean() / max(b.mean(), 1e-12))
    out["ratio_interval"] = [float(np.percentile(ratio, 2.5)), float(np.percentile(ratio, 97.5))]
    if sd > 0:
        t = stats.ttest_rel(a, b)
        out["t_test"] = {"t": float(t.statistic), "p": float(t.pvalue), "df": n - 1}
        out["cohens_dz"] = float(d.mean() / sd)
    nz = d[d != 0]
    if len(nz):
        w = stats.wilcoxon(a, b, zero_method="wilcox")
        r = stats.rankdata(np.abs(nz))
        plus, minus = float(r[nz > 0].sum()), float(r[nz < 0].sum())
        out["wilcoxon"] = {"statistic": float(w.statistic), "p": float(w.pvalue), "nonzero": int(len(nz))}
        out["rank_biserial"] = (plus - minus) / (plus + minus)
    return out


def rates(successes_a, successes_b) -> dict:
    """Success rates with Wilson intervals, and the exact McNemar test on discordant pairs."""
    a, b = np.asarray(successes_a, bool), np.asarray(successes_b, bool)
    test = mcnemar(a, b)
    return {"a": float(a.mean()), "a_ci": list(wilson(int(a.sum()), len(a))),
            "b": float(b.mean()), "b_ci": list(wilson(int(b.sum()), len(b))),
            "discordant": [test["a_only"], test["b_only"]], "mcnemar_p": test["p"]}
