"""The Panda's physics kitchen end to end: a recording of the task, replayed with the physics,
puts the lid on the pot as MuJoCo measures it; the physics experiment's trial does too."""

from __future__ import annotations

import numpy as np
from cli_in_process import afford

from afford.sim.experiment import protocol
from afford.sim.experiment.physics_experiment import one_trial
from afford.sim.logged_poses import read_logged_poses

SCENE = "scenes/kitchen_physics_panda.yaml"
POT_TOP = np.array([0.55, 0.20, 0.12])  # the pot's cover point: where the lid's base goes


def _on_the_pot(T: np.ndarray, within: float) -> bool:
    lateral = np.linalg.norm(T[:2, 3] - POT_TOP[:2])
    return bool(lateral < within and abs(T[2, 3] - POT_TOP[2]) < 0.005 and T[2, 2] > np.cos(np.radians(5)))


def test_a_recorded_lid_on_the_pot_replays_with_the_lid_measured_on_the_pot(tmp_path):
    op, log = tmp_path / "op.csv", tmp_path / "log.csv"
    r = afford("operator", SCENE, "--task", "grasp lid; cover pot; release", "-o", str(op))
    assert r.returncode == 0, r.stderr
    r = afford("simulate", SCENE, "--operator", str(op), "--physics", "-o", str(log))
    assert r.returncode == 0, r.stderr
    assert "INTERACTION(lid, pot)" in r.stdout and "measured at the end (physics): lid at" in r.stdout
    poses = read_logged_poses(log)
    assert poses is not None and set(poses[0]) == {"lid", "scoop"}
    assert np.allclose(poses[0]["lid"][:3, 3], [0.45, -0.15, 0.0], atol=1e-3)  # where the scene puts it
    assert _on_the_pot(poses[-1]["lid"], 0.01)
    assert np.allclose(poses[-1]["scoop"][:3, 3], [0.40, 0.35, 0.0], atol=1e-3)  # never touched


def test_the_physics_experiments_trial_runs_on_the_panda():
    r = one_trial(SCENE, protocol.MAIN[0], 0, 2)
    assert r.success and r.carried and r.released and r.picked is not None
    assert r.lateral < 0.03 and abs(r.height) < 0.01
