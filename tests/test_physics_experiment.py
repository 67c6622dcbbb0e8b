"""`afford experiment --physics`: pick and place in MuJoCo, judged from the lid's measured pose."""

from __future__ import annotations

import json

import pytest
from cli_in_process import afford

from afford import build_graph, compile_supervisor, loads_scene
from afford.physics.feedback import MeasuredWorld
from afford.physics.robot_description import description_for
from afford.physics.step import PhysicsArm
from afford.physics.world import build_world
from afford.sim.experiment import protocol
from afford.sim.experiment.params import PlaceParams
from afford.sim.experiment.physics_experiment import physics_scene
from afford.sim.experiment.place_trial import place_geometry, run_place_trial

KITCHEN = physics_scene().read_text(encoding="utf-8")


def _rig(text: str, cond):
    scene = loads_scene(text, "k.yaml")[0]
    spec = compile_supervisor(build_graph(scene), scene)
    sup = protocol.supervisor_for(spec, cond)
    world = MeasuredWorld(PhysicsArm(build_world(scene, description_for("baxter", "left")), None))
    return sup, world, place_geometry(spec, "lid")


@pytest.fixture(scope="module")
def kitchen():
    return _rig(KITCHEN, protocol.MAIN[0])


def test_a_successful_trial_leaves_the_lid_measured_upright_on_the_pot(kitchen):
    sup, world, geo = kitchen
    r = run_place_trial(sup, world, protocol.MAIN[0], 0, 2, geo)
    assert r.success and r.grasped and r.carried and r.released
    lid = world.last.poses["lid"][:3, 3]
    assert abs(lid[2] - 0.07) < 0.005  # on the pot's top (its height 0.12 over the table at -0.05)
    assert abs(lid[0] - 0.80) < 0.03 and abs(lid[1] - 0.25) < 0.03
    assert r.picked is not None and 0 < r.picked < r.time < PlaceParams().time_limit
    # the same trial again on the same rig: every trial starts from the scene, not the last one's end
    again = run_place_trial(sup, world, protocol.MAIN[0], 0, 2, geo)
    assert (again.time, again.lateral, again.tilt) == (r.time, r.lateral, r.tilt)


def test_a_lid_wider_than_the_open_fingers_is_never_carried_and_the_trial_fails():
    wide = KITCHEN.replace("{kind: cylinder, radius: 0.02, height: 0.08", "{kind: cylinder, radius: 0.035, height: 0.08")
    assert wide != KITCHEN
    sup, world, geo = _rig(wide, protocol.MAIN[0])
    r = run_place_trial(sup, world, protocol.MAIN[0], 0, 2, geo)
    assert not r.carried and not r.success
    assert r.time == PlaceParams().time_limit  # a failure counts with the limit


@pytest.mark.parametrize("edit, message", [
    (("    shape: {kind: cylinder, radius: 0.02, height: 0.08, offset: [0, 0, 0.04]}\n    mass: 0.15\n", ""),
     "lid needs a shape"),
    (("    actions: [cover]\n", ""), "INTERACTION"),
])
def test_a_scene_without_a_shaped_lid_or_its_place_is_refused(edit, message, tmp_path):
    from afford.errors import InputError
    from afford.sim.experiment.physics_experiment import run_physics_experiment

    scene = tmp_path / "k.yaml"
    scene.write_text(KITCHEN.replace(*edit))
    assert scene.read_text() != KITCHEN
    with pytest.raises(InputError, match=message):
        run_physics_experiment(tmp_path / "out", trials=2, scene=scene)


@pytest.mark.parametrize("args", [["-j", "2"], ["--physics", "-j", "0"],
                                  ["--physics", "--trials", "1"], ["--physics", "--scene", "missing.yaml"],
                                  ["--physics", "--robot", "ur5"]])
def test_bad_options_exit_2(args, tmp_path):
    r = afford("experiment", *args, "-o", str(tmp_path / "out"))
    assert r.returncode == 2 and "Traceback" not in r.stderr


@pytest.mark.slow  # eight trials, and worker processes that import afford and build the world
def test_one_and_two_processes_write_the_same_summary(tmp_path):
    runs = {}
    for jobs in ("1", "2"):
        r = afford("experiment", "--physics", "--trials", "2", "--seed", "3", "-j", jobs, "-o", str(tmp_path / jobs))
        assert r.returncode == 0, r.stderr
        runs[jobs] = (tmp_path / jobs / "summary.json").read_text()
    assert runs["1"] == runs["2"]
    s = json.loads(runs["1"])
    assert s["physics"] and [t["trial"] for t in s["trial_results"]["fixture"]] == [0, 1]
    assert (tmp_path / "1" / "report.md").read_text().startswith("# Pick and place with real grasps")
