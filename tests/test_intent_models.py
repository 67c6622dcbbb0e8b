"""The classifiers: probabilities over any object count, files, training and evaluation."""

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.errors import DataError, InputError
from afford.intent.dataset import Trial
from afford.intent.evaluate import evaluate, wilson
from afford.intent.layouts import sample_layout, simulate_trials
from afford.intent.models import load_model, make_model, model_from_dict, save_model
from afford.intent.models.default import DefaultModel


@pytest.fixture(scope="module")
def data():
    return simulate_trials(8, 3, seed=11), simulate_trials(4, 3, seed=12)


@pytest.fixture(scope="module")
def models(data):
    train, _ = data
    return {
        "mincost": make_model("mincost").fit(train),
        "default": DefaultModel(hidden=6).fit(train),
        "paper": make_model("paper").fit(train),
    }


def _stream(seed, n):
    rng = np.random.default_rng(seed)
    lay = sample_layout(rng, n)
    goal = lay.objects[rng.integers(n)]
    t = np.arange(0, 1.5, 1 / 30)
    s = np.clip(t / 1.2, 0, 1)[:, None]
    x = lay.rest + s * (goal - lay.rest) + rng.normal(0, 0.005, (len(t), 3))
    return t, x, lay.objects


@settings(max_examples=15, deadline=None)
@given(st.integers(1, 10), st.integers(0, 10_000))
def test_probabilities_sum_to_one_for_any_object_count(models, n, seed):
    t, x, objs = _stream(seed, n)
    for kind in ("mincost", "default"):
        pr = models[kind].predictor([f"n{i}" for i in range(n)])
        for tk, xk in zip(t, x):
            p = pr.update(float(tk), xk, objs)
            assert p.shape == (n,)
            assert np.all(p >= 0) and p.sum() == pytest.approx(1.0)


def test_paper_model_sums_to_one_and_refuses_another_count(models):
    t, x, objs = _stream(5, 3)
    pr = models["paper"].predictor(["pot", "lid", "scoop"])
    for tk, xk in zip(t, x):
        assert pr.update(float(tk), xk, objs).sum() == pytest.approx(1.0)
    with pytest.raises(InputError):
        models["paper"].predictor(["a", "b", "c", "d"])


def test_default_model_ignores_names_and_order(models):
    t, x, objs = _stream(7, 4)
    m = models["default"]
    p1 = m.predictor(list("abcd"))
    p2 = m.predictor(["x1", "x2", "x3", "x4"])
    perm = np.array([2, 0, 3, 1])
    p3 = m.predictor(list("wxyz"))
    for tk, xk in zip(t, x):
        a = p1.update(float(tk), xk, objs)
        b = p2.update(float(tk), xk, objs)
        c = p3.update(float(tk), xk, objs[perm])
    assert a == pytest.approx(b)
    assert c == pytest.approx(a[perm])


@pytest.mark.parametrize("kind", ["mincost", "default", "paper"])
def test_model_file_round_trip(models, data, kind, tmp_path):
    m = models[kind]
    path = tmp_path / "m.json"
    save_model(m, path)
    m2 = load_model(path)
    trial = data[1][0]
    assert m2.predict_trial(trial) == pytest.approx(m.predict_trial(trial))


@pytest.mark.parametrize("change,msg", [
    (lambda d: d.pop("kind"), "kind"),
    (lambda d: d.update(format=99), "format"),
    (lambda d: d.update(a=[float("nan")] * len(d["a"])), "non-finite"),
    (lambda d: d.update(W=[[0.0]]), "shape"),
    (lambda d: d.pop("temperature"), "temperature"),
    (lambda d: d.update(filter={"sigma": -1}), "filter"),
])
def test_bad_model_files_raise_data_error(models, tmp_path, change, msg):
    d = json.loads(json.dumps(models["default"].to_dict()))
    change(d)
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(d))
    with pytest.raises(DataError, match=msg) as e:
        load_model(p)
    assert str(p) in str(e.value)
    with pytest.raises(DataError):
        model_from_dict([1, 2])


def test_training_beats_chance_and_eval_reports_the_interface_keys(models, data):
    r = evaluate(models["default"], data[1])
    assert set(r["accuracy_at"]) == {"0.25", "0.5", "1.0"}
    assert r["accuracy_at"]["1.0"] > 0.6  # chance is 1/3
    for s, (lo, hi) in r["accuracy_at_ci"].items():
        assert lo <= r["accuracy_at"][s] <= hi
    m = np.array(r["confusion"]["matrix"])
    assert m.shape == (len(r["confusion"]["labels"]),) * 2
    assert m.trace() / m.sum() == pytest.approx(r["accuracy"], abs=0.15)


def test_mincost_beta_is_fitted(models):
    assert models["mincost"].beta != pytest.approx(20.0)  # the untrained default
    assert models["mincost"].beta > 1.0


def test_wilson_interval():
    lo, hi = wilson(8, 10)
    assert 0.49 < lo < 0.5 and 0.94 < hi < 0.95  # the textbook values 0.490, 0.943
    assert wilson(0, 10)[0] == 0.0 and wilson(10, 10)[1] == pytest.approx(1.0)
    assert wilson(5, 10)[0] < wilson(50, 100)[0] < 0.5  # more trials, narrower


def _wilson_as_written_before(successes: float, n: int, z: float = 1.959964) -> tuple[float, float]:
    """The score formula afford computed by hand before it called scipy, to hold the figures."""
    p = successes / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (max(0.0, centre - half), min(1.0, centre + half))


@pytest.mark.parametrize("n", [1, 2, 7, 10, 60, 300, 1800])
def test_wilson_gives_the_figures_of_before(n):
    """Whole counts (scipy) and fractional ones (a mean of per-trial fractions) alike: the same
    interval as before to far below the digits a report prints."""
    for k in [*range(n + 1), *(x + 0.37 for x in range(n))]:
        assert wilson(k, n) == pytest.approx(_wilson_as_written_before(k, n), abs=1e-8), k
    assert wilson(0, 0) == (0.0, 1.0)


def test_shipped_model_loads_and_works_for_any_count():
    from afford.intent.models import shipped_model

    m = shipped_model()
    assert m.kind == "learned" and load_model("default").to_dict() == m.to_dict()
    for n in (1, 2, 7):
        t, x, objs = _stream(n, n)
        pr = m.predictor([f"o{i}" for i in range(n)])
        p = [pr.update(float(tk), xk, objs) for tk, xk in zip(t, x)][-1]
        assert p.sum() == pytest.approx(1.0)


@pytest.mark.parametrize("name, features", [("intent_default_v1.json", "v1"),
                                            ("intent_default_scale_free.json", "scale_free")])
def test_earlier_shipped_model_files_still_load_and_predict(name, features, data):
    """Issue 4's shipped file (v1 features) and issue 13's first one (scale-free, no gate,
    no direction fit) are golden copies of files users may hold: they load, with the gate
    they did not have off, and still find the target of clean reaches by their end."""
    from pathlib import Path

    m = load_model(Path(__file__).parent / "data" / name)
    assert m.kind == "default" and m.feature_set == features and m.gate == 0.0 and m.late_gate == 0.0
    held = json.loads((Path(__file__).parent / "data" / name).read_text())
    assert "gate" not in held and "late_gate" not in held
    right = [int(np.argmax(m.predict_trial(tr)[-1])) == tr.label for tr in data[1]]
    assert np.mean(right) >= 0.9
    assert model_from_dict(m.to_dict()).to_dict() == m.to_dict()


def test_predictions_do_not_depend_on_the_frame(models, data):
    """Features are distances and angles: rotating and shifting a trial changes nothing."""
    from afford.intent.dataset import Trial

    tr = data[1][1]
    c, s = np.cos(0.7), np.sin(0.7)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) @ np.array([[1, 0, 0], [0, c, s], [0, -s, c]])
    shift = np.array([1.5, -2.0, 0.3])
    moved = Trial(tr.target, tr.names, tr.objects @ R.T + shift, tr.t, tr.x @ R.T + shift)
    for kind in ("mincost", "default", "paper"):
        assert models[kind].predict_trial(moved) == pytest.approx(models[kind].predict_trial(tr), abs=1e-6)


def test_sampling_rate_changes_little(models):
    """One reach tracked at 30 Hz and at 120 Hz: the same answer, similar probabilities."""
    from afford.intent.operator import OPERATORS, observe, plan_reach, with_ranges

    rng = np.random.default_rng(9)
    lay = sample_layout(rng, 4, hard=0.0)
    reach = plan_reach(rng, lay.rest, lay.objects[2], OPERATORS["default"], onset=0.3)
    finals = []
    for rate in (30.0, 120.0):
        op = with_ranges(OPERATORS["default"], rate=rate, sigma=(0.004, 0.004), outlier_rate=0.0,
                         dropout_rate=0.0, latency=(0.1, 0.1))
        t, x, _ = observe(np.random.default_rng(1), reach, op)
        pr = models["default"].predictor(lay.names)
        P = np.array([pr.update(float(tk), xk, lay.objects) for tk, xk in zip(t, x)])
        finals.append(P[np.searchsorted(t, 0.3 + 0.1 + reach.duration * 0.8)])
    assert np.argmax(finals[0]) == np.argmax(finals[1]) == 2
    assert finals[0] == pytest.approx(finals[1], abs=0.15)


def test_the_issue_13_model_does_not_care_how_large_the_reach_is():
    """Scale-free features: the same reach and layout 1.6 times larger (same timing, so
    faster) gives nearly the same probabilities early in the reach (where they are far
    from 0 and 1); only the tracker's noise scales (V0, the rest radius) are absolute.
    (The model shipped before the `learned` one: its golden copy.)"""
    from pathlib import Path

    from afford.intent.operator import OPERATORS, observe, plan_reach, with_ranges

    m = load_model(Path(__file__).parent / "data" / "intent_default_fit.json")
    assert m.feature_set == "scale_free_fit" and m.gate > 0 and m.late_gate > 0
    rng = np.random.default_rng(4)
    lay = sample_layout(rng, 5, hard=0.0)
    reach = plan_reach(rng, lay.rest, lay.objects[1], OPERATORS["default"], onset=0.3)
    op = with_ranges(OPERATORS["default"], sigma=(0.003, 0.003), outlier_rate=0.0, dropout_rate=0.0,
                     latency=(0.1, 0.1))
    t, x, _ = observe(np.random.default_rng(2), reach, op)
    out = []
    for k in (1.0, 1.6):
        P = m.predict_trial(Trial(lay.names[1], lay.names, lay.rest + k * (lay.objects - lay.rest), t,
                                  lay.rest + k * (x - lay.rest)))
        out.append(P[np.searchsorted(t, 0.4 + np.array([0.2, 0.3, 0.4]) * reach.duration)])
    assert np.argmax(out[0][-1]) == np.argmax(out[1][-1]) == 1
    assert out[0] == pytest.approx(out[1], abs=0.05)


def test_the_gate_leaves_the_start_of_a_movement_to_mincost(models):
    """score = min-cost's logp + L/R / (L/R + gate) x the learned part: with nothing
    travelled the learned part is silent, and it grows with the path."""
    from afford.intent.features_scale_free import FEATURES_SCALE_FREE

    m = models["default"]
    assert m.gate > 0
    tr = FEATURES_SCALE_FREE.index("travelled")
    F = np.random.default_rng(3).normal(size=(5, m.n_features))
    F[:, tr] = 0.0
    np.testing.assert_allclose(m.scores(F), m.prior(F))
    F[:, tr] = 3.0
    learned = m.scores(F) - m.prior(F)
    gate, m.gate = m.gate, 0.0
    full = m.scores(F) - m.prior(F)
    m.gate = gate
    np.testing.assert_allclose(learned, full * 3.0 / (3.0 + gate))


def test_the_late_gate_keeps_distance_and_heading_features_out_early(models):
    """LATE_FEATURES enter the learned part shrunk towards their training mean by
    L/R / (L/R + late_gate): with nothing travelled they change nothing, while the other
    features still do; at L/R = t they count t / (t + late_gate) of their deviation."""
    from afford.intent.features_scale_free import FEATURES_SCALE_FREE
    from afford.intent.models.default import LATE_FEATURES

    m = models["default"]
    assert m.late_gate > 0
    tr = FEATURES_SCALE_FREE.index("travelled")
    late = [FEATURES_SCALE_FREE.index(c) for c in LATE_FEATURES]
    rng = np.random.default_rng(5)
    F = m.mu + m.sd * rng.normal(size=(4, m.n_features))
    gate, m.gate = m.gate, 0.0  # the learned part at full weight, so that only the late gate acts
    try:
        F[:, tr] = 0.0
        G = F.copy()
        G[:, late] += 3.0 * m.sd[late]
        np.testing.assert_allclose(m.scores(G), m.scores(F))
        G = F.copy()
        G[:, FEATURES_SCALE_FREE.index("excess")] += 3.0
        assert not np.allclose(m.scores(G), m.scores(F))
        F[:, tr] = 0.7
        k = 0.7 / (0.7 + m.late_gate)
        G = F.copy()
        G[:, late] = m.mu[late] + k * (F[:, late] - m.mu[late])
        want = m.scores(F)
        lg, m.late_gate = m.late_gate, 0.0
        np.testing.assert_allclose(m.scores(G), want)
        m.late_gate = lg
    finally:
        m.gate = gate


@pytest.mark.parametrize("key", ["gate", "late_gate"])
def test_a_model_file_with_a_bad_gate_is_refused(models, tmp_path, key):
    d = models["default"].to_dict()
    for bad in (-1.0, 1e9, "x"):
        d[key] = bad
        p = tmp_path / "m.json"
        p.write_text(json.dumps(d))
        with pytest.raises(DataError, match=key):
            load_model(p)
