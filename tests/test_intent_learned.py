"""The `learned` model: mincost plus what a dataset's operators teach, shrunk by grouped
cross-validation (docs/intent.md, "Models")."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.errors import DataError
from afford.intent.evaluate import evaluate
from afford.intent.features_goal import LEARNED_FEATURES, step_scores
from afford.intent.layouts import simulate_trials
from afford.intent.models import load_model, make_model, model_from_dict, save_model, shipped_model
from afford.intent.models.learned import LearnedModel, one_se_choice, trial_groups
from afford.intent.models.mincost import MinCost
from afford.intent.operator import OperatorParams
from tests.cli_in_process import afford

ABOVE = OperatorParams(approach_height=(0.2, 0.2))  # a gripper approaching from above


@pytest.fixture(scope="module")
def above():
    """Operators who stop 20 cm above the object: training and test trials."""
    return simulate_trials(24, 6, 101, 3, ABOVE), simulate_trials(10, 6, 102, 3, ABOVE)


@pytest.fixture(scope="module")
def above_model(above):
    return make_model("learned").fit(above[0])


vec = st.lists(st.floats(-2, 2), min_size=3, max_size=3)


@settings(max_examples=200, deadline=None)
@given(vec, vec, vec, st.floats(0, 3), st.lists(vec, min_size=1, max_size=7),
       st.lists(st.floats(-3, 3), min_size=len(LEARNED_FEATURES), max_size=len(LEARNED_FEATURES)),
       st.floats(0, 1), st.booleans(), st.booleans())
def test_the_run_time_float_path_scores_as_the_training_arrays_do(p, v, S, L, goals, wsd, lam, slow, at_start):
    """step_scores (plain floats, one step) and goal_features (arrays, many steps) are two
    writings of one score: they agree for any geometry, a hand at rest, a goal at S."""
    v = [c * 1e-3 for c in v] if slow else v
    if at_start:
        goals[0] = list(S)
    z = LearnedModel._logits(np.array([p]), np.array([v]), np.array([S]), np.array([L]), np.array([goals]),
                             lam, 25.0, np.array(wsd))[0]
    assert step_scores(p, v, S, L, goals, 25.0, wsd, lam) == pytest.approx(z.tolist(), rel=1e-9, abs=1e-9)


def test_it_learns_where_operators_stop_and_beats_mincost_there(above, above_model):
    """Operators who stop 20 cm above the object: `mincost`, which scores the path towards
    the object's point, cannot see that a hand resting there has arrived; the learned
    model finds the offset, keeps its learned part (λ > 0) and names the target."""
    m = above_model
    assert m.use_offset and m.cv["groups"] == "layout" and m.cv["n_groups"] == 24
    assert m.offset[2] == pytest.approx(0.2, abs=0.03) and np.all(np.abs(m.offset[:2]) < 0.04)
    test = above[1]
    ours, theirs = evaluate(m, test)["accuracy_at"]["1.0"], evaluate(load_model("mincost"), test)["accuracy_at"]["1.0"]
    assert ours >= 0.9 and ours >= theirs + 0.15


def test_what_one_operator_teaches_another_does_not_use_shrinks_to_mincost():
    """Two operators: one stops 20 cm above the objects, the other 20 cm below. Held out
    by operator (meta.operator), what is learnt from one misleads on the other, so the
    cross-validation keeps neither the offset nor the learned part: the model is then
    exactly `mincost` (its own β)."""
    below = OperatorParams(approach_height=(-0.2, -0.2))
    trials = []
    for k, (name, op) in enumerate((("over", ABOVE), ("under", below), ("over2", ABOVE), ("under2", below))):
        for tr in simulate_trials(6, 6, 200 + k, 3, op):
            tr.meta["operator"] = name
            trials.append(tr)
    m = make_model("learned").fit(trials)
    assert m.cv["groups"] == "operator" and m.cv["n_groups"] == 4
    assert not m.use_offset and m.shrink == 0.0
    same = MinCost(m.beta0)
    for tr in simulate_trials(2, 3, 300, 3, ABOVE):
        np.testing.assert_array_equal(m.predict_trial(tr), same.predict_trial(tr))


def test_doubt_favours_mincost():
    """The one-standard-error rule: a candidate only as good as mincost within the noise
    gives mincost; one clearly better on every group is taken."""
    rng = np.random.default_rng(0)
    noisy = 1.0 + rng.normal(0, 0.05, (6, 5))
    noisy[:, 4] -= 0.01  # best on average by less than its standard error
    assert one_se_choice(noisy) == 0
    clear = np.tile([1.0, 0.9, 0.8, 0.7, 0.6], (6, 1)) + rng.normal(0, 0.001, (6, 5))
    assert one_se_choice(clear) == 4


def test_groups_are_operators_then_sessions_then_layouts(above):
    trials = above[0][:12]
    assert trial_groups(trials)[0] == "layout" and len(set(trial_groups(trials)[1])) == 2
    for k, tr in enumerate(trials):
        tr.meta["session"] = k % 3
    try:
        what, groups = trial_groups(trials)
        assert what == "session" and sorted(set(groups)) == [0, 1, 2]
    finally:
        for tr in trials:
            tr.meta.pop("session")


def test_fewer_than_two_groups_cannot_be_validated_so_mincost(above):
    one_layout = above[0][:6]
    m = make_model("learned").fit(one_layout)
    assert m.cv["n_groups"] == 1 and not m.use_offset and m.shrink == 0.0


def test_file_round_trip_and_bad_fields(tmp_path, above_model):
    path = tmp_path / "m.json"
    save_model(above_model, path)
    back = load_model(path)
    assert back.to_dict() == above_model.to_dict()
    tr = simulate_trials(1, 1, 7, 3, ABOVE)[0]
    np.testing.assert_array_equal(back.predict_trial(tr), above_model.predict_trial(tr))
    d = json.loads(path.read_text())
    for field, value in (("offset", [0, 0, 9.0]), ("shrink", 2), ("use_offset", 1), ("w", [0.0]), ("beta0", -1), ("sd", [0.0] * 16)):
        with pytest.raises(DataError, match=field):
            model_from_dict({**d, field: value}, "m.json")


def test_at_a_movements_start_every_object_ties(above_model):
    """Before the hand moves, every goal's excess is 0 and the learned part is gated off:
    no object is preferred (ties predict nothing), with the learned part fully on too."""
    from afford.intent.dataset import Trial

    t = np.arange(20) / 30.0
    objs = np.array([[0.6, -0.2, 0.0], [0.7, 0.0, 0.0], [0.8, 0.2, 0.0]])
    still = Trial("a", ("a", "b", "c"), objs, t, np.tile([0.45, 0.0, 0.15], (20, 1)))
    for m in (above_model, above_model.with_choice(True, 1.0)):
        assert np.ptp(m.predict_trial(still), axis=1).max() < 1e-12


def test_the_shipped_model_is_learned_and_loads_by_name():
    m = shipped_model()
    assert m.kind == "learned" and load_model("default").to_dict() == m.to_dict()
    assert m.cv["groups"] == "operator" and m.cv["n_groups"] == 5


def test_cli_trains_the_learned_model_by_default(tmp_path):
    assert afford("intent", "dataset", "--layouts", "4", "--trials", "3", "--seed", "3", "-o", "d",
                  cwd=tmp_path).returncode == 0
    res = afford("intent", "train", "d", "-o", "m.json", cwd=tmp_path)
    assert res.returncode == 0 and "learned model trained on 12 trials" in res.stdout, res.stderr
    assert json.loads((tmp_path / "m.json").read_text())["kind"] == "learned"
    res = afford("intent", "eval", "m.json", "d", "--json", cwd=tmp_path)
    assert res.returncode == 0 and 0 <= json.loads(res.stdout)["accuracy"] <= 1
