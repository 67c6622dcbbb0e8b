"""Honest ties: a model that cannot tell predicts nothing, the trigger never engages on a
tie, `eval` counts no prediction as wrong and says how often, and the order the objects
are listed in changes no score."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.cli import main
from afford.intent.dataset import Trial, write_dataset
from afford.intent.decision import NONE, decide, predicted, tied
from afford.intent.evaluate import score_trials, summarise
from afford.intent.layouts import simulate_trials
from afford.intent.models import load_model, shipped_model
from afford.intent.trigger import Trigger, TriggerParams


def test_equal_top_probabilities_predict_nothing():
    P = np.array([[0.25, 0.25, 0.25, 0.25], [0.4, 0.4, 0.2, 0.0], [0.2, 0.5, 0.3, 0.0],
                  [0.3, 0.3 + 1e-12, 0.4 - 1e-12, 0.0], [0.45, 0.45 + 1e-6, 0.1 - 1e-6, 0.0]])
    assert predicted(P).tolist() == [NONE, NONE, 1, 2, 1]
    assert decide(P[0]) is None and decide(P[2]) == 1
    assert decide(np.array([1.0])) == 0  # one object: nothing to tell apart
    # the lower two equal, the best clear: a prediction
    assert predicted(np.array([0.6, 0.2, 0.2])) == 0
    assert tied(np.array([0.6, 0.2, 0.2])).tolist() == [False, True, True]
    assert tied(np.array([0.3, 0.3, 0.4])).tolist() == [True, True, False]


def _still(n=3, samples=20):
    t = np.arange(samples) / 30.0
    return Trial("o1", tuple(f"o{i}" for i in range(n)),
                 np.column_stack([np.linspace(0.6, 0.8, n), np.linspace(-0.3, 0.3, n), np.zeros(n)]),
                 t, np.tile([0.45, 0.0, 0.15], (samples, 1)))


@pytest.mark.parametrize("name", ["mincost", "default"])
def test_before_any_motion_the_models_predict_nothing(name):
    """A hand that has not moved from where its movement starts gives every object the
    same score: no object is predicted (before, the arg-max named the first-listed one)."""
    m = load_model(name) if name == "mincost" else shipped_model()
    P = m.predict_trial(_still())
    assert np.all(predicted(P) == NONE)


def test_the_trigger_never_engages_on_a_tie():
    """A threshold low enough for a 50/50 split still engages nothing while it lasts."""
    trig = Trigger(TriggerParams(on=0.5, off=0.3, hold=0.0))
    both = frozenset("ab")
    assert [trig.update(0.1 * k, {"a": 0.5, "b": 0.5}, both) for k in range(5)] == [None] * 5
    assert trig.update(0.6, {"a": 0.5, "b": 0.5}, frozenset("a")) is None  # b not allowed: still a tie
    assert trig.update(0.7, {"a": 0.6, "b": 0.4}, both) == "a"
    # three-way: a tie of the two best blocks, whatever the third
    trig = Trigger(TriggerParams(on=0.4, off=0.2, hold=0.0))
    assert trig.update(0.0, {"a": 0.4, "b": 0.4, "c": 0.2}, frozenset("abc")) is None


def test_the_classifier_source_does_not_call_two_states_of_one_object_a_tie():
    """Nodes at one place share its probability: they are one object to the model, not a
    tie, so a reach to it still engages; a source told that two places tie does not."""
    from afford.intent.classifier_source import ClassifierIntent

    src = ClassifierIntent(load_model("mincost"), threshold=0.6, release=0.3, hold=0.0)
    objects = {"lock_closed": np.array([0.7, 0.2, 0.0]), "lock_open": np.array([0.7, 0.2, 0.0]),
               "cup": np.array([0.7, -0.2, 0.0])}
    allowed = frozenset(objects)
    start, goal = np.array([0.45, 0.0, 0.15]), objects["lock_closed"]
    got = set()
    for k in range(60):
        s = min(k / 30.0, 1.0)
        got.add(src.update(k / 30.0, start + s * (goal - start), objects, allowed))
    assert got & {"lock_closed", "lock_open"}
    assert "cup" not in got


def _reversed(tr: Trial) -> Trial:
    return Trial(tr.target, tr.names[::-1], tr.objects[::-1].copy(), tr.t, tr.x, tr.meta, tr.source)


def _cut(tr: Trial, fraction: float) -> Trial:
    """The trial recorded from `fraction` of its samples on (cut while the hand moves)."""
    k = int(fraction * len(tr.t))
    return Trial(tr.target, tr.names, tr.objects, tr.t[k:] - tr.t[k], tr.x[k:], {}, tr.source)


def _figures(r: dict) -> dict:
    keys = ("accuracy", "accuracy_at", "accuracy_at_fraction", "no_prediction", "short_trials",
            "onset", "confusion")
    return {k: r[k] for k in keys}


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(2, 4), model=st.sampled_from(["mincost", "default"]),
       cut=st.floats(0.0, 0.4))
def test_the_order_of_the_objects_changes_no_score(seed, n, model, cut):
    """Reversing the objects' order in every trial of a dataset (some cut while moving, so
    that horizons fall on samples before any motion was seen) leaves every figure as it was."""
    trials = [_cut(tr, cut) if k % 2 else tr for k, tr in enumerate(simulate_trials(2, 2, seed, n_objects=n))]
    m = load_model(model) if model == "mincost" else shipped_model()
    a = summarise(score_trials(m, trials))
    b = summarise(score_trials(m, [_reversed(tr) for tr in trials]))
    assert _figures(a) == _figures(b)
    assert a["nll_at"] == pytest.approx(b["nll_at"], abs=1e-9)


def _eval(argv, capsys) -> str:
    with pytest.raises(SystemExit) as e:
        main(["intent", "eval", *argv])
    assert e.value.code == 0
    return capsys.readouterr().out


def test_eval_counts_no_prediction_as_wrong_and_says_how_often(tmp_path, capsys):
    """Still hands (no motion) and a reach: the still trials are wrong at every horizon,
    counted as without a prediction, in JSON and in the text a person reads."""
    trials = [_still(samples=60) for _ in range(2)] + simulate_trials(1, 2, 7)
    write_dataset(tmp_path / "d", trials)
    r = json.loads(_eval(["mincost", str(tmp_path / "d"), "--json"], capsys))
    assert all(v >= 2 for kind in r["no_prediction"].values() for v in kind.values())
    assert all(v <= 0.5 for v in r["accuracy_at"].values())  # the two still trials are wrong
    assert sum(r["confusion"]["no_prediction"]) >= 2 * len(r["curve"]["t"]) // 2
    text = _eval(["mincost", str(tmp_path / "d")], capsys)
    assert "2 without a prediction" in text and "none" in text
