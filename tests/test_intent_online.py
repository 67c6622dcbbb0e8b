"""`afford intent eval --online`: each trial predicted before it is learned from, in session order."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np

from afford.intent import online
from afford.intent.dataset import Trial
from afford.intent.layouts import simulate_trials
from afford.intent.online import Prequential, session_order
from tests.cli_in_process import afford


class Spy:
    """A model that says, per trial it predicts, which trials it was trained on."""

    kind = "spy"
    log: list[tuple[str, tuple[str, ...]]] = []

    def __init__(self, trained_on: tuple[str, ...] = ()):
        self.trained_on = trained_on

    def fit(self, trials, seed=0, progress=None):
        if len(trials) < 3:
            raise ValueError("too few")
        return Spy(tuple(t.source for t in trials))

    def predict_trial(self, trial: Trial) -> np.ndarray:
        Spy.log.append((trial.source, self.trained_on))
        return np.full((len(trial.t), len(trial.names)), 1.0 / len(trial.names))


def test_no_trial_is_predicted_by_a_model_that_has_seen_it(monkeypatch):
    monkeypatch.setattr(online, "make_model", lambda kind: Spy())
    trials = [replace(t, source=f"trial{i}") for i, t in enumerate(simulate_trials(4, 2, seed=1))]
    Spy.log = []
    pre = Prequential(Spy(), "spy", every=2)
    for tr in trials:
        pre.predict_trial(tr)
    assert [name for name, _ in Spy.log] == [t.source for t in trials]
    for k, (name, seen) in enumerate(Spy.log):
        assert name not in seen and set(seen) <= {t.source for t in trials[:k]}
    assert Spy.log[4][1] == tuple(t.source for t in trials[:4])  # retrained after 4: the first 2 were too few
    assert pre.retrained == 3 and pre.refused == 1


def test_session_order_follows_the_reaches_start_times():
    trials = simulate_trials(3, 1, seed=2)
    timed = [replace(t, meta={**t.meta, "start": s}) for t, s in zip(trials, (5.0, 1.0, 3.0))]
    assert [t.meta["start"] for t in session_order(timed)] == [1.0, 3.0, 5.0]
    assert session_order(trials) == list(trials)  # without start times: as given


def test_eval_online_reports_how_often_it_learnt(tmp_path):
    made = afford("intent", "dataset", "--layouts", "10", "--trials", "3", "-o", str(tmp_path / "ds"))
    assert made.returncode == 0, made.stderr
    out = afford("intent", "eval", "mincost", str(tmp_path / "ds"), "--online", "--every", "10", "--json")
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    assert r["online"] == {"learn": "learned", "every": 10, "retrained": 3, "not_trainable": 0}
    assert r["trials"] == 30 and "online" in r["model"]
