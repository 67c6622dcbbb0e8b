"""Bench section "intent": per-tick prediction time, and (not quick) a small train/eval.

intent_predict_us: the shipped default model's predictor, per 30 Hz sample (each one a full
filter + features + model evaluation, the worst case: at higher input rates the model is
evaluated at most 30 times a second), for 3 and 10 objects; intent_source_us the same
through ClassifierIntent (model + trigger), as the run time calls it; mincost for 3 and 10
objects and paper for 3 beside it; intent_source_us_100hz the source fed at 100 Hz (the
supervisor's rate: ClassifierIntent passes at most 30 samples a second on to the model).

The cost rule (docs/intent.md): the shipped model at most COST_RATIO times mincost's p50
per sample in the same run, and the source's p99 at 100 Hz under SOURCE_P99_US. The
shipped model is timed as it ships, and also with its learned part on (`intent_predict_us_learned_on`:
the same parameters with the shrinkage λ = 1), so the rule is checked whatever λ a
training run chose.
"""

from __future__ import annotations

from time import perf_counter, perf_counter_ns
from typing import Any

import numpy as np

from afford.intent.layouts import simulate_trials
from afford.intent.models import make_model, shipped_model
from afford.intent.models.learned import LearnedModel

COST_RATIO = 3.0  # the shipped model per sample, at most this many times mincost's
SOURCE_P99_US = 1000.0  # [µs] the source's p99 per tick at 100 Hz input


def _pct(ns: list[int]) -> dict[str, float]:
    a = np.asarray(ns, float) / 1e3
    return {"p50": round(float(np.percentile(a, 50)), 2), "p99": round(float(np.percentile(a, 99)), 2)}


def _stream(n: int, seed: int, samples: int, rate: float = 30.0):
    rng = np.random.default_rng(seed)
    objs = np.column_stack([rng.uniform(0.55, 0.85, n), rng.uniform(-0.35, 0.35, n), np.full(n, -0.05)])
    t = np.arange(samples) / rate
    phase = (t % 2.0) / 1.2  # reaches to and fro, with rests
    s = np.clip(phase, 0, 1) ** 2
    x = np.array([0.45, 0.0, 0.15]) + np.outer(s, objs[0] - [0.45, 0.0, 0.15])
    return t, x + rng.normal(0, 0.005, x.shape), objs


def _time_predictor(model, n: int, samples: int) -> dict:
    t, x, objs = _stream(n, n, samples)
    pr = model.predictor([f"o{i}" for i in range(n)])
    ns = []
    for k in range(samples):
        t0 = perf_counter_ns()
        pr.update(float(t[k]), x[k], objs)
        ns.append(perf_counter_ns() - t0)
    return _pct(ns[30:])


def _time_source(model, n: int, samples: int, rate: float = 30.0) -> dict:
    from afford.intent.classifier_source import ClassifierIntent

    t, x, objs = _stream(n, n, samples, rate)
    objects = {f"o{i}": objs[i] for i in range(n)}
    allowed = frozenset(objects)
    src = ClassifierIntent(model)
    ns = []
    for k in range(samples):
        t0 = perf_counter_ns()
        src.update(float(t[k]), x[k], objects, allowed)
        ns.append(perf_counter_ns() - t0)
    return _pct(ns[30:])


def run(quick: bool = False, progress=None) -> dict:
    samples = 600 if quick else 3000
    model = shipped_model()
    out: dict[str, Any] = {
        "intent_predict_us": {str(n): _time_predictor(model, n, samples) for n in (3, 10)},
        "intent_source_us": {str(n): _time_source(model, n, samples) for n in (3, 10)},
        "intent_source_us_100hz": {str(n): _time_source(model, n, samples, 100.0) for n in (3, 10)},
    }
    if isinstance(model, LearnedModel):
        on = model.with_choice(True, 1.0)
        out["intent_predict_us_learned_on"] = {str(n): _time_predictor(on, n, samples) for n in (3, 10)}
    train = simulate_trials(6, 3, 1)
    mincost = make_model("mincost").fit(train)
    out["intent_predict_us_by_model"] = {
        "mincost": _time_predictor(mincost, 3, samples),
        "mincost_10": _time_predictor(mincost, 10, samples),
        "paper": _time_predictor(make_model("paper").fit(train), 3, samples),
    }
    out["intent_cost_rule"] = cost_rule(out)
    if not quick:
        from afford.intent.evaluate import evaluate

        train = simulate_trials(60, 6, 101)
        test = simulate_trials(20, 6, 102)
        t0 = perf_counter()
        m = make_model("learned").fit(train)
        out["intent_train_s"] = round(perf_counter() - t0, 2)
        out["intent_train_trials"] = len(train)
        r = evaluate(m, test)
        out["intent_eval_accuracy_at"] = {k: round(v, 3) for k, v in r["accuracy_at"].items()}
    return out


def cost_rule(out: dict) -> dict:
    """The shipped model's p50 per sample over mincost's, per object count (3 and 10; with
    its learned part on as well, if it has one), and whether the rule holds."""
    by = out["intent_predict_us_by_model"]
    base = {"3": by["mincost"]["p50"], "10": by["mincost_10"]["p50"]}
    ratios = {f"{n} objects": round(v["p50"] / base[n], 2) for n, v in out["intent_predict_us"].items()}
    ratios.update({f"{n} objects, learned part on": round(v["p50"] / base[n], 2)
                   for n, v in out.get("intent_predict_us_learned_on", {}).items()})
    p99 = max(v["p99"] for v in out["intent_source_us_100hz"].values())
    return {"ratio_to_mincost": ratios, "source_p99_100hz_us": p99,
            "met": max(ratios.values()) <= COST_RATIO and p99 < SOURCE_P99_US}


def table(result: dict) -> list[tuple[str, str]]:
    rows = []
    for n, v in result["intent_predict_us"].items():
        rows.append((f"intent predict, {n} objects", f"p50 {v['p50']:.1f} µs, p99 {v['p99']:.1f} µs"))
    for n, v in result["intent_source_us"].items():
        rows.append((f"intent source (model + trigger), {n} objects",
                     f"p50 {v['p50']:.1f} µs, p99 {v['p99']:.1f} µs"))
    for n, v in result.get("intent_source_us_100hz", {}).items():
        rows.append((f"intent source at 100 Hz input (model fed at 30 Hz), {n} objects",
                     f"p50 {v['p50']:.1f} µs, p99 {v['p99']:.1f} µs"))
    for k, v in result.get("intent_predict_us_by_model", {}).items():
        name, _, n = k.partition("_")
        rows.append((f"intent predict {name}, {n or 3} objects", f"p50 {v['p50']:.1f} µs, p99 {v['p99']:.1f} µs"))
    for n, v in result.get("intent_predict_us_learned_on", {}).items():
        rows.append((f"intent predict, learned part on, {n} objects", f"p50 {v['p50']:.1f} µs, p99 {v['p99']:.1f} µs"))
    rule = result.get("intent_cost_rule")
    if rule:
        ratios = ", ".join(f"{k} {v:.2f}x" for k, v in rule["ratio_to_mincost"].items())
        rows.append((f"intent cost rule (<= {COST_RATIO:g}x mincost, source p99 < {SOURCE_P99_US:g} µs at 100 Hz)",
                     f"{'met' if rule['met'] else 'NOT met'}: {ratios}; p99 {rule['source_p99_100hz_us']:.0f} µs"))
    if "intent_train_s" in result:
        rows.append((f"intent train learned ({result['intent_train_trials']} trials)",
                     f"{result['intent_train_s']:.1f} s"))
        acc = result["intent_eval_accuracy_at"]
        rows.append(("intent accuracy at 0.25/0.5/1.0 s", " / ".join(f"{acc[k]:.2f}" for k in acc)))
    return rows
