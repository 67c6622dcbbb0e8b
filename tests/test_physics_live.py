"""`afford run --robot mujoco`: the live loop's robot simulated in MuJoCo, poses fed back."""

from __future__ import annotations

import numpy as np
import pytest

from afford.cli import cli
from afford.cli.common import run_guarded
from afford.cli.live_endpoints import open_robot

SCENE = "scenes/kitchen_physics.yaml"


def test_the_measured_pose_of_a_moved_object_reaches_the_supervisor():
    from afford.runtime.supervisor import Supervisor

    sup = Supervisor(SCENE)
    robot = open_robot("mujoco", "left", sup.q, scene=SCENE)
    robot.attach(sup)
    robot.send(sup.q, 0.0)
    assert np.allclose(sup.objects["lid"], [0.70, -0.05, -0.05], atol=1e-3)  # resting where the scene puts it
    robot.world.arm.place("lid", [0.60, 0.05, -0.05], yaw=0.4)  # someone moved it
    robot.send(sup.q, 0.0)
    assert np.allclose(sup.objects["lid"], [0.60, 0.05, -0.05], atol=1e-3)
    state = robot.read_state()
    assert np.allclose(state.q, sup.q, atol=0.01)  # the servos hold the arm at its command


def test_the_mujoco_robot_needs_the_scene_file_and_says_so(tmp_path, capsys):
    code = run_guarded(cli, ["run", "generated/kitchen_physics/supervisor.json", "--input",
                             "replay:scenes/recordings/kitchen_operator.csv", "--robot", "mujoco",
                             "--seconds", "1", "-o", str(tmp_path / "l.csv")])
    err = capsys.readouterr().err
    assert code == 2 and "needs the scene file" in err and "Traceback" not in err


@pytest.mark.slow
def test_the_kitchen_recording_runs_live_on_the_mujoco_robot(tmp_path, capsys):
    code = run_guarded(cli, ["run", SCENE, "--input", "replay:scenes/recordings/kitchen_operator.csv",
                             "--robot", "mujoco", "-o", str(tmp_path / "l.csv")])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "ended: input finished" in out and "INTERACTION(lid, pot)" in out
    assert "limit violations: 0" in out
