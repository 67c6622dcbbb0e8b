"""Training-free models are models: named in eval and simulate without a training run;
and a hand resting at its goal keeps pointing at it."""

import csv
import json

import numpy as np
import pytest

from afford.cli import main
from afford.errors import DataError
from afford.intent.models import load_model
from afford.intent.models.mincost import MinCost
from afford.intent.operator import min_jerk


def main_rc(argv):
    with pytest.raises(SystemExit) as e:
        main(argv)
    return e.value.code


def test_mincost_loads_by_name_and_paper_says_how_to_get_one(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # no file called mincost here
    assert isinstance(load_model("mincost"), MinCost)
    with pytest.raises(DataError, match="afford intent train"):
        load_model("paper")


def test_eval_mincost_without_training(tmp_path, capsys):
    d = tmp_path / "d"
    assert main_rc(["intent", "dataset", "--layouts", "3", "--trials", "3", "--seed", "4", "-o", str(d)]) == 0
    capsys.readouterr()
    assert main_rc(["intent", "eval", "mincost", str(d), "--against", "default", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["model"] == "mincost" and r["against"]["model"] == "learned"  # `default` names the shipped model, a learned one
    assert r["paired"]["trials"] == 9 and set(r["paired"]["time"]) == {"0.1", "0.25", "0.5", "0.75"}


def test_simulate_with_mincost_engages(tmp_path, capsys):
    log = tmp_path / "log.csv"
    rc = main_rc(["simulate", "scenes/kitchen.yaml", "--operator", "scenes/recordings/kitchen_operator.csv",
                  "--intent", "mincost", "-o", str(log), "--quiet"])
    assert rc == 0
    with open(log, newline="") as f:
        intents = {row["intent"] for row in csv.DictReader(f)}
    assert intents - {""}  # some target was predicted


def test_mincost_keeps_its_answer_while_the_hand_rests_at_the_goal():
    objects = np.array([[0.7, 0.2, 0.0], [0.7, -0.2, 0.0], [0.85, 0.0, 0.0]])
    start = np.array([0.45, 0.0, 0.15])
    t = np.arange(0, 4.0, 1 / 30)
    s = min_jerk((t - 0.3) / 1.0)[:, None]
    x = start + s * (objects[0] - start) + np.random.default_rng(0).normal(0, 0.003, (len(t), 3))
    pr = MinCost(beta=20.0).predictor(["a", "b", "c"])
    P = np.array([pr.update(float(tk), xk, objects) for tk, xk in zip(t, x)])
    arrived = int(np.searchsorted(t, 1.3))
    # 2.7 s of rest at the goal: the answer stands (before the fix S moved to the goal
    # after 0.4 s of rest and the probabilities fell back to uniform)
    assert np.all(np.argmax(P[arrived:], axis=1) == 0)
    assert P[-1, 0] >= P[arrived, 0] - 0.05
