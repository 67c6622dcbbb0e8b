"""The same task compiled, performed and simulated on every known robot, checked against that robot's own URDF.

The URDF is read here with pinocchio alone (not through afford.ik's reduced model): each logged
joint stays inside the URDF's position limits and moves no faster than its velocity limit.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml

from afford.robots import arms_of, known_robots, robot_data
from tests.cli_in_process import afford

TASK = "grasp cube; put tray; release"
DT = 0.01
LOGGED = 1e-6  # the log's values are rounded to six decimals


def _tool_home(name: str) -> np.ndarray:
    """Where the tool is at the robot's home posture (only to place the objects)."""
    from afford.ik.kinematics import Kinematics
    from afford.ik.robot import load_arm

    model = load_arm(arms_of(name)[0] if arms_of(name) else None, name)
    return Kinematics(model).fk(model.home)[0]


def _urdf_model(name: str) -> pin.Model:
    from afford.ik.robot import example_robot_data_file

    return pin.buildModelFromUrdf(str(example_robot_data_file(robot_data(name, arms_of(name)[0] if arms_of(name) else None).urdf)))


def _scene(name: str, folder: Path) -> Path:
    """A cube 10 cm below the tool's home point and a tray 12 cm beside it: within every arm's reach."""
    p = _tool_home(name)
    side = np.array([-p[1], p[0], 0.0])
    side = 0.12 * side / np.linalg.norm(side)
    cube, tray = p - [0, 0, 0.10], p + side - [0, 0, 0.12]
    doc = {"afford": 1, "scene": f"every_{name}", "robot": {"name": name, "actions": ["grasp"]},
           "objects": [
               {"name": "tray", "pose": {"position": [round(float(v), 4) for v in tray]},
                "slots": [{"name": "put", "region": {"center": [0, 0, 0.05], "size": [0.08, 0.08, 0.06]}}]},
               {"name": "cube", "pose": {"position": [round(float(v), 4) for v in cube]}, "actions": ["put"],
                "slots": [{"name": "grasp", "approach": {"point": [0, 0, 0.02], "axis": [0, 0, 1],
                                                         "radius": 0.05, "depth": 0.15}}]}]}
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


@pytest.mark.parametrize("name", known_robots())
def test_the_same_task_runs_on_every_known_robot_within_its_urdfs_limits(name: str, tmp_path: Path):
    scene = _scene(name, tmp_path)
    assert afford("check", str(scene)).returncode == 0
    op = afford("operator", str(scene), "--task", TASK, "-o", str(tmp_path / "op.csv"))
    assert op.returncode == 0, op.stderr
    assert "INTERACTION(cube, tray)" in op.stdout
    sim = afford("simulate", str(scene), "--operator", str(tmp_path / "op.csv"), "-o", str(tmp_path / "log.csv"))
    assert sim.returncode == 0, sim.stderr
    assert "INTERACTION(cube, tray)" in sim.stdout and "joint limit or speed violations: 0" in sim.stdout

    data = robot_data(name, arms_of(name)[0] if arms_of(name) else None)
    with open(tmp_path / "log.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    n = len(data.joints)
    assert [c for c in rows[0] if c.startswith("q") and c[1:].isdigit()] == [f"q{k}" for k in range(n)]
    q = np.array([[float(r[f"q{k}"]) for k in range(n)] for r in rows])
    full = _urdf_model(name)
    for k, joint in enumerate(data.joints):
        j = full.joints[full.getJointId(joint)]
        speed = min(float(full.velocityLimit[j.idx_v]), data.limits.get(joint, {}).get("velocity", math.inf))
        assert np.abs(np.diff(q[:, k])).max() <= speed * DT + 2 * LOGGED, joint
        if j.nq == 2:
            continue  # a continuous joint has no position limits
        lo, hi = float(full.lowerPositionLimit[j.idx_q]), float(full.upperPositionLimit[j.idx_q])
        assert lo - LOGGED <= q[:, k].min() and q[:, k].max() <= hi + LOGGED, (joint, lo, hi)
    ee = np.array([[float(r[f"ee_{a}"]) for a in "xyz"] for r in rows])
    cref = np.array([[float(r[f"cref_{a}"]) for a in "xyz"] for r in rows])
    assert np.median(np.linalg.norm(ee - cref, axis=1)) < 1e-3  # the arm follows its reference


KITCHENS = sorted(p for p in (Path(__file__).parents[1] / "scenes").glob("kitchen_*.yaml") if p.stem != "kitchen_physics")


def test_a_kitchen_is_bundled_for_each_robot_family():
    names = {p.stem.removeprefix("kitchen_") for p in KITCHENS}
    assert {"panda", "ur5", "xarm7", "kinova", "z1", "so101"} <= names


@pytest.mark.parametrize("scene", KITCHENS, ids=lambda p: p.stem)
def test_each_bundled_kitchen_is_reached_and_its_task_done(scene: Path, tmp_path: Path):
    """The paper's task on each robot's kitchen: no warning (every object in reach, no funnels that
    overlap), and the lid covers the pot, the scoop fills it, within the arm's limits."""
    check = afford("check", str(scene))
    assert check.returncode == 0 and "warning" not in check.stderr, check.stderr
    task = "grasp lid; cover pot; release; grasp scoop; fill pot; release"
    op = afford("operator", str(scene), "--task", task, "-o", str(tmp_path / "op.csv"))
    assert op.returncode == 0, op.stderr
    sim = afford("simulate", str(scene), "--operator", str(tmp_path / "op.csv"), "-o", str(tmp_path / "log.csv"))
    assert sim.returncode == 0, sim.stderr
    for state in ("INTERACTION(lid, pot)", "INTERACTION(scoop, pot)"):
        assert state in sim.stdout
    assert "joint limit or speed violations: 0" in sim.stdout
