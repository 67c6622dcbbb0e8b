"""Goals in datasets: a trial may say where the hand goes for each object (its slot's point)."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from afford.errors import DataError
from afford.intent.dataset import read_dataset, trial_from_json, trial_text, write_dataset
from afford.intent.evaluate import evaluate
from afford.intent.layouts import simulate_trials
from afford.intent.models import load_model
from afford.intent.operator import OPERATORS, with_ranges

BASE = {"target": "lid", "objects": {"lid": [0.7, 0.0, 0.0], "pot": [0.8, 0.2, 0.0]},
        "t": [0.0, 0.1, 0.2], "x": [[0.4, 0.0, 0.3], [0.5, 0.0, 0.2], [0.6, 0.0, 0.1]]}


def test_a_trials_goals_are_what_the_models_see_and_its_objects_are_kept_beside_them():
    tr = trial_from_json({**BASE, "goals": {"lid": [0.7, 0.0, 0.04]}})
    np.testing.assert_allclose(tr.objects, [[0.7, 0.0, 0.04], [0.8, 0.2, 0.0]])  # pot: no goal, its position
    np.testing.assert_allclose(tr.origins, [[0.7, 0.0, 0.0], [0.8, 0.2, 0.0]])
    text = trial_text(tr)
    assert json.loads(text) == {**BASE, "goals": {"lid": [0.7, 0.0, 0.04], "pot": [0.8, 0.2, 0.0]}}
    assert text == json.dumps(tr.to_json(), separators=(",", ":"))
    plain = trial_from_json(BASE)
    assert plain.origins is None and "goals" not in trial_text(plain)


@pytest.mark.parametrize("goals", [{"cup": [0, 0, 0]}, [[0, 0, 0]], {"lid": [0, 0]}, {"lid": [0, 0, float("nan")]}])
def test_bad_goals_are_refused_naming_the_file(goals):
    with pytest.raises(DataError, match="t.json"):
        trial_from_json({**BASE, "goals": goals}, "t.json")


def test_operators_who_stop_above_the_object_are_read_by_mincost_once_the_goals_say_so(tmp_path: Path):
    """Reaches that end 20 cm above each object: mincost, which scores the path towards the
    points it is given, reads them far better from the goals than from the objects' origins."""
    op = with_ranges(OPERATORS["default"], approach_height=(0.2, 0.2))
    trials = simulate_trials(12, 3, seed=5, operator=op)
    lifted = [replace(t, objects=t.objects + [0.0, 0.0, 0.2], origins=t.objects) for t in trials]
    write_dataset(tmp_path / "d", lifted)
    back = read_dataset(tmp_path / "d")
    np.testing.assert_allclose(back[0].objects, lifted[0].objects, atol=1e-6)
    mincost = load_model("mincost")
    at_origins = evaluate(mincost, trials)["accuracy_at"]["1.0"]
    at_goals = evaluate(mincost, back)["accuracy_at"]["1.0"]
    assert at_goals >= at_origins + 0.15, (at_origins, at_goals)


def test_the_importer_takes_goal_columns(tmp_path: Path):
    from tests.cli_in_process import afford

    (tmp_path / "a.csv").write_text("t,x,y,z,target\n0,0.4,0,0.3,lid\n0.1,0.5,0,0.2,lid\n0.2,0.6,0,0.1,lid\n")
    (tmp_path / "objs.csv").write_text("name,x,y,z,goal_x,goal_y,goal_z\nlid,0.7,0,0,0.7,0,0.04\npot,0.8,0.2,0,,,\n")
    out = afford("intent", "import", str(tmp_path / "a.csv"), "--objects", str(tmp_path / "objs.csv"),
                 "-o", str(tmp_path / "ds"))
    assert out.returncode == 0, out.stderr
    data = json.loads((tmp_path / "ds" / "trial_00000.json").read_text())
    assert data["goals"] == {"lid": [0.7, 0.0, 0.04], "pot": [0.8, 0.2, 0.0]}
    assert data["objects"]["lid"] == [0.7, 0.0, 0.0]
    (tmp_path / "objs.csv").write_text("name,x,y,z,goal_x,goal_y,goal_z\nlid,0.7,0,0,0.7,x,0.04\n")
    bad = afford("intent", "import", str(tmp_path / "a.csv"), "--objects", str(tmp_path / "objs.csv"),
                 "-o", str(tmp_path / "ds2"))
    assert bad.returncode == 2 and "objs.csv:2" in bad.stderr
