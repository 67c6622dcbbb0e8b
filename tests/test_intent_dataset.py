"""The dataset format, the simulated operator, and `afford intent` on the command line."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.cli import main
from afford.errors import DataError
from afford.intent.dataset import read_dataset, read_trial, write_dataset
from afford.intent.layouts import DIST, sample_layout, simulate_trials
from afford.intent.operator import OPERATORS, min_jerk, plan_reach


def _good():
    return {"target": "b", "objects": {"a": [0.7, 0.1, 0.0], "b": [0.7, -0.1, 0.0]},
            "t": [0.0, 0.1, 0.2], "x": [[0.4, 0, 0.1], [0.45, 0, 0.1], [0.5, 0, 0.1]]}


def test_round_trip(tmp_path):
    trials = simulate_trials(2, 2, seed=1)
    write_dataset(tmp_path, trials)
    back = read_dataset(tmp_path)
    assert len(back) == 4
    for a, b in zip(trials, back):
        assert a.target == b.target and a.names == b.names
        assert np.allclose(a.x, b.x, atol=1e-6) and np.allclose(a.t, b.t, atol=1e-6)
    # the same trials give the same bytes
    write_dataset(tmp_path / "again", trials)
    assert (tmp_path / "again" / "trial_00000.json").read_bytes() == (tmp_path / "trial_00000.json").read_bytes()


@pytest.mark.parametrize("change,msg", [
    (lambda d: d.pop("x"), "missing key 'x'"),
    (lambda d: d.update(target="c"), "not among the objects"),
    (lambda d: d["x"][1].__setitem__(0, float("nan")), "non-finite"),
    (lambda d: d.update(t=[0.0, 0.2, 0.1]), "not strictly increasing"),
    (lambda d: d.update(t=[0.0, 0.1]), "samples"),
    (lambda d: d["objects"].update(c=[1, 2]), "object 'c'"),
    (lambda d: d.update(objects={}), "non-empty"),
])
def test_bad_trials_name_the_file_and_the_problem(tmp_path, change, msg):
    d = _good()
    change(d)
    p = tmp_path / "t1.json"
    p.write_text(json.dumps(d))
    with pytest.raises(DataError, match=msg) as e:
        read_trial(p)
    assert str(e.value).startswith(str(p))


def test_invalid_json_and_empty_folder(tmp_path):
    p = tmp_path / "t.json"
    p.write_text('{"target": "a",\n "objects": }')
    with pytest.raises(DataError, match=r"t\.json:2:\d+: invalid JSON"):
        read_trial(p)
    (tmp_path / "empty").mkdir()
    with pytest.raises(DataError, match="no trial files"):
        read_dataset(tmp_path / "empty")


def test_min_jerk_peak_speed():
    tau = np.linspace(0, 1, 2001)
    v = np.gradient(min_jerk(tau), tau)
    assert v.max() == pytest.approx(1.875, abs=1e-3)  # Flash & Hogan: 1.875 D/T
    assert min_jerk(np.array([0.0, 1.0])).tolist() == [0.0, 1.0]


def test_layouts_respect_the_distances():
    rng = np.random.default_rng(4)
    for n in (1, 3, 6):
        lay = sample_layout(rng, n, hard=0.5)
        d = np.linalg.norm(lay.objects - lay.rest, axis=1)
        assert np.all((d >= DIST[0] - 1e-9) & (d <= DIST[1] + 1e-9))
        assert len(set(lay.names)) == n


def test_reach_bows_within_its_range():
    rng = np.random.default_rng(5)
    op = OPERATORS["default"]
    for _ in range(20):
        start, goal = np.array([0.45, 0, 0.15]), np.array([0.75, 0.1, -0.05])
        r = plan_reach(rng, start, goal, op)
        x = r.position(np.linspace(r.onset, r.onset + r.duration, 200))
        axis = (r.aim - start) / np.linalg.norm(r.aim - start)
        rel = x - start
        lateral = np.linalg.norm(rel - np.outer(rel @ axis, axis), axis=1)
        D = np.linalg.norm(goal - start)
        assert op.bow[0] * D * 0.9 <= lateral.max() <= op.bow[1] * D * 1.3
        assert np.linalg.norm(r.position([r.end])[0] - goal) < 1e-6


def test_cli_dataset_train_eval(tmp_path, capsys):
    d = tmp_path / "d"
    assert main_rc(["intent", "dataset", "--layouts", "4", "--trials", "3", "--seed", "3", "-o", str(d)]) == 0
    m = tmp_path / "m.json"
    assert main_rc(["intent", "train", str(d), "--model", "mincost", "-o", str(m)]) == 0
    capsys.readouterr()
    assert main_rc(["intent", "eval", str(m), str(d), "--json", "--plot", str(tmp_path / "p.png")]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out["accuracy_at"]) == {"0.25", "0.5", "1.0"} and 0 <= out["accuracy"] <= 1
    assert (tmp_path / "p.png").stat().st_size > 1000
    # bad input: exit 2 and a one-line message, no traceback
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "x.json").write_text("[]")
    assert main_rc(["intent", "eval", str(m), str(tmp_path / "bad")]) == 2
    err = capsys.readouterr().err
    assert "x.json" in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def main_rc(argv):
    with pytest.raises(SystemExit) as e:
        main(argv)
    return e.value.code


json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-5, 5) | st.floats(allow_nan=True) | st.text(max_size=4),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=3), inner, max_size=3),
    max_leaves=12)


@settings(max_examples=150, deadline=None)
@given(st.dictionaries(st.sampled_from(["target", "objects", "t", "x", "meta"]), json_values))
def test_any_json_is_a_trial_or_a_data_error(d):
    from afford.intent.dataset import trial_from_json

    base = _good()
    base.update(d)
    try:
        tr = trial_from_json(base, "f.json")
    except DataError as e:
        assert str(e).startswith("f.json: ")
        return
    assert tr.target in tr.names and np.all(np.diff(tr.t) > 0) and np.all(np.isfinite(tr.x))


def test_paper_model_with_two_objects():
    from afford.intent.models import make_model

    train = simulate_trials(6, 2, seed=21, n_objects=2)
    m = make_model("paper").fit(train)
    P = m.predict_trial(train[0])
    assert P.shape[1] == 2 and np.allclose(P.sum(axis=1), 1.0)
