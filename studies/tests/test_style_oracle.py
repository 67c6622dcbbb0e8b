"""The style oracle (studies.style_oracle): the Bayes classifier that bounds what any
model can do on a simulated operator style. It must simulate the style it claims to know,
use no sample past the one it answers at, and be right where the answer is plain."""

import json

import numpy as np
import pytest

from afford.intent.evaluate import score_trials, summarise
from afford.intent.models import load_model
from studies.operator_styles import STYLES, simulate_style, styled_reach
from studies.style_oracle import StyleOracle, _paths, cli, main


@pytest.mark.parametrize("name", ["smooth", "quick", "hesitant", "cut", "sloppy"])
def test_oracle_draws_the_reaches_the_style_makes(name):
    # the generator's reaches and the oracle's, from one start to one object: the same
    # mean and spread of the hand at each elapsed time (to Monte Carlo error, ~2 mm here)
    style = STYLES[name]
    start, obj = np.array([0.45, 0.0, 0.15]), np.array([0.75, 0.2, -0.05])
    elapsed = np.array([-0.1, 0.1, 0.3, 0.6, 1.0])
    rng = np.random.default_rng(1)
    real = []
    for _ in range(1500):
        lift = np.array([0.0, 0.0, rng.uniform(*style.params.approach_height)])
        goal = obj + lift + rng.normal(0.0, style.params.endpoint, 3)
        reach = styled_reach(rng, start, goal, style)
        real.append(reach.position(reach.onset + elapsed))
    real_a = np.array(real)
    o = StyleOracle(name, particles=1500, seed=2)
    drawn = _paths(o._draw(start, obj), start, elapsed)
    assert np.abs(real_a.mean(axis=0) - drawn.mean(axis=0)).max() < 0.006
    assert np.abs(real_a.std(axis=0) - drawn.std(axis=0)).max() < 0.006
    assert np.allclose(drawn[:, 0], start, atol=1e-6)  # at rest before the onset


def test_truth_is_kept_without_changing_the_trials():
    plain = simulate_style("cut", layouts=2, trials=3, seed=11)
    kept = simulate_style("cut", layouts=2, trials=3, seed=11, truth=True)
    for a, b in zip(plain, kept):
        assert np.array_equal(a.t, b.t) and np.array_equal(a.x, b.x)
        assert "start" not in a.meta and len(b.meta["start"]) == 3


@pytest.mark.parametrize("knows", ["truth", "style", "others"])
def test_oracle_answers_at_each_sample_from_the_samples_before_it(knows):
    tr = simulate_style("cut", layouts=1, trials=1, seed=4, truth=True, n_objects=4)[0]
    before = StyleOracle("cut", particles=500, seed=0, knows=knows).predict_trial(tr)
    k = len(tr.t) // 3
    changed = type(tr)(tr.target, tr.names, tr.objects, tr.t, tr.x.copy(), tr.meta)
    changed.x[k:] += 0.2  # everything after sample k moves away
    after = StyleOracle("cut", particles=500, seed=0, knows=knows).predict_trial(changed)
    assert np.allclose(before[:k], after[:k])
    assert np.allclose(before.sum(axis=1), 1.0)


def test_oracle_needs_the_truth():
    tr = simulate_style("smooth", layouts=1, trials=1, seed=4)[0]
    with pytest.raises(ValueError, match="truth=True"):
        StyleOracle("smooth", particles=10).predict_trial(tr)


@pytest.mark.parametrize("knows", ["truth", "style"])
def test_oracle_is_at_least_as_right_as_mincost_at_half_the_reach(knows):
    # two objects, half of the reach seen, the style known: right nearly always, and never
    # less often than mincost; a broken likelihood (a sign, a frame, an onset off by the
    # latency, a start not integrated out) is near chance (0.5)
    trials = simulate_style("smooth", layouts=6, trials=4, seed=21, n_objects=2, hard=0.0, truth=True)
    oracle = StyleOracle("smooth", particles=4000, seed=0, knows=knows)
    r = summarise(score_trials(oracle, trials, (0.1, 0.5)))["accuracy_at_fraction"]["time"]["0.5"]
    base = summarise(score_trials(load_model("mincost"), trials, (0.1, 0.5)))["accuracy_at_fraction"]["time"]["0.5"]
    assert r >= 0.9 and r >= base


def test_oracle_knows_only_truth_style_or_others():
    with pytest.raises(ValueError, match="truth, style, others"):
        StyleOracle("smooth", knows="everything")


def test_leave_one_style_out_oracle_draws_from_the_other_styles_only():
    oracle = StyleOracle("quick", particles=400, knows="others")
    assert [p.style for p in oracle._priors] == [v for k, v in STYLES.items() if k != "quick"]
    assert all(p.particles == 100 for p in oracle._priors)


def test_study_writes_both_oracles_beside_mincost(tmp_path):
    res = main(tmp_path, styles=("hesitant",), layouts=1, particles=200, knows=("truth", "style"))
    hard = res["test_sets"]["hard"]["hesitant"]
    assert hard["trials"] == 10 and set(hard["accuracy_at_fraction"]) == {"oracle", "oracle_style", "mincost", "shipped"}
    assert set(hard["against_mincost"]) == {"oracle", "oracle_style", "shipped"}
    md = (tmp_path / "style_oracle.md").read_text()
    assert "### Test set: desk" in md and "| hesitant | oracle_style | 25 % time |" in md
    assert json.loads((tmp_path / "style_oracle.json").read_text())["knows"] == ["truth", "style"]


@pytest.mark.parametrize("args, why", [(["--knows", "all"], "--knows takes truth, style, others"),
                                       (["--styles", "lazy"], "unknown style lazy"),
                                       (["--particles", "0"], "--particles must be at least 1")])
def test_study_refuses_what_it_cannot_do(tmp_path, capsys, args, why):
    with pytest.raises(SystemExit) as e:
        cli([str(tmp_path), *args])
    err = capsys.readouterr().err
    assert e.value.code == 2 and "error:" in err and why in err and not list(tmp_path.iterdir())
