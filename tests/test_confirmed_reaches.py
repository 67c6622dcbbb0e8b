"""Labels for free: the reaches the supervisor confirmed, kept as intention trials."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from afford.runtime import Supervisor
from afford.sim.confirmed_reaches import ConfirmedReaches
from tests.cli_in_process import afford
from tests.test_runtime import PointIK

ROOT = Path(__file__).resolve().parents[1]


def _walk(sup: Supervisor, reaches: ConfirmedReaches, t: float, a, b, gripper: float = 0.0, n: int = 20,
          intent: str | None = None) -> float:
    for s in np.linspace(0.0, 1.0, n):
        t += 0.01
        r = sup.step(t, np.asarray(a) + s * (np.asarray(b) - np.asarray(a)), gripper, intent=intent)
        reaches.tick(sup, t, r)
    return t


def test_a_grasp_confirms_its_reach_and_a_left_action_drops_it(kitchen_spec):
    sup = Supervisor(kitchen_spec, ik=PointIK())
    reaches = ConfirmedReaches()
    lid = np.array(sup.objects["lid"]) + [0, 0, 0.04]
    start = [0.6, 0.1, 0.3]
    t = _walk(sup, reaches, 0.0, start, lid + [0, 0, 0.2])
    t = _walk(sup, reaches, t, lid + [0, 0, 0.2], lid + [0, 0, 0.1], intent="lid", n=2)
    assert sup.state == "ACTION(lid)"
    t = _walk(sup, reaches, t, lid + [0, 0, 0.1], lid + [0.5, 0, 0.5])  # out of the funnel: left
    assert sup.state == "FREE_MOTION" and reaches.trials == []
    sup.reset()
    reaches = ConfirmedReaches()
    t = _walk(sup, reaches, 0.0, start, lid + [0, 0, 0.1])
    t = _walk(sup, reaches, t, lid + [0, 0, 0.1], lid, intent="lid", n=5)
    for _ in range(60):  # close the gripper at the grasp point and dwell
        t += 0.01
        reaches.tick(sup, t, sup.step(t, lid, 1.0))
        if sup.state != "ACTION(lid)":
            break
    assert sup.state == "FREE_MOTION(lid)"
    (trial,) = reaches.trials
    assert trial.target == "lid" and set(trial.names) == {"lid", "scoop"}
    assert trial.t[0] == 0.0 and np.all(np.diff(trial.t) > 0)
    np.testing.assert_allclose(trial.x[0], start)  # from the free state's first tick ...
    entered = next(at for at, state in sup.entered if state == "ACTION(lid)")
    assert abs(trial.meta["start"] + trial.t[-1] - (entered - 0.01)) < 1e-9  # ... to the last before ACTION(lid)


def test_simulate_writes_the_confirmed_reaches_as_a_dataset_that_eval_reads(tmp_path):
    scene, rec = ROOT / "scenes/kitchen.yaml", ROOT / "scenes/recordings/kitchen_operator.csv"
    out = afford("simulate", str(scene), "--operator", str(rec), "-o", str(tmp_path / "log.csv"),
                 "--reaches", str(tmp_path / "reaches"), "-q")
    assert out.returncode == 0, out.stderr
    files = sorted((tmp_path / "reaches").glob("trial_*.json"))
    assert files and f"reaches: {len(files)} confirmed" in out.stdout
    grasped = [json.loads(f.read_text())["target"] for f in files]
    assert set(grasped) <= {"lid", "scoop"}
    ev = afford("intent", "eval", "mincost", str(tmp_path / "reaches"))
    assert ev.returncode == 0 and f"on {len(files)} trials" in ev.stdout
    again = afford("simulate", str(scene), "--operator", str(rec), "-o", str(tmp_path / "log.csv"),
                   "--reaches", str(rec))
    assert again.returncode == 2  # never over the recording


def test_a_live_session_writes_its_confirmed_reaches(tmp_path):
    scene = ROOT / "scenes/kitchen.yaml"
    op = afford("operator", str(scene), "--task", "grasp lid", "-o", str(tmp_path / "op.csv"))
    assert op.returncode == 0, op.stderr
    run = afford("run", str(scene), "--input", f"replay:{tmp_path / 'op.csv'}", "--robot", "sim", "--no-realtime",
                 "-q", "-o", str(tmp_path / "session.csv"), "--reaches", str(tmp_path / "reaches"))
    assert run.returncode == 0, run.stderr
    (only,) = sorted((tmp_path / "reaches").glob("trial_*.json"))
    assert json.loads(only.read_text())["target"] == "lid" and "reaches: 1 confirmed" in run.stdout
