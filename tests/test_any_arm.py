"""Any arm: the known robots' data files, the SX chain against pinocchio, and the IK tick on each arm."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.errors import IKError, InputError
from afford.ik import ArmIK
from afford.ik.chain import as_numpy_check
from afford.ik.kinematics import Kinematics
from afford.ik.robot import example_robot_data_file, load_arm, load_urdf_arm
from afford.robots import arms_of, known_robots, robot_data

ROBOTS = ("baxter", "kinova", "panda", "so100", "so101", "ur10", "ur3", "ur5", "xarm7", "z1")
unit = st.floats(0.0, 1.0, allow_nan=False)


def _model(name: str):
    return load_arm("left" if arms_of(name) else None, name)


def _q(model, fractions: list[float]) -> np.ndarray:
    lo, hi = model.sample_range()
    return lo + (hi - lo) * np.resize(np.array(fractions), model.n)


def _assert_chain_matches_pinocchio(model, q: np.ndarray) -> None:
    p, R, J = Kinematics(model).fk_jacobian(q)
    p_sx, R_sx, J_sx = as_numpy_check(model.model, model.frame_id, q)
    np.testing.assert_allclose(p_sx, p, atol=1e-12)
    np.testing.assert_allclose(R_sx, R, atol=1e-12)
    np.testing.assert_allclose(J_sx, J, atol=1e-12)


def test_the_shipped_data_files_are_the_known_robots():
    assert known_robots() == ROBOTS
    for name in ROBOTS:
        data = robot_data(name)
        assert len(data.home) == len(data.joints) and data.tool


@pytest.mark.parametrize("name", ROBOTS)
@settings(max_examples=15, deadline=None)
@given(fractions=st.lists(unit, min_size=7, max_size=7))
def test_the_chain_matches_pinocchio_on_every_known_robot(name, fractions):
    model = _model(name)
    _assert_chain_matches_pinocchio(model, _q(model, fractions))


@pytest.mark.parametrize("name", ROBOTS)
def test_every_named_joint_and_frame_is_in_the_robots_urdf(name):
    """The data file's arm joints, gripper joints and tool frame, read against the URDF itself."""
    import xml.etree.ElementTree as ET

    root = ET.parse(example_robot_data_file(robot_data(name, arms_of(name)[0] if arms_of(name) else None).urdf)).getroot()
    joints = {j.get("name") for j in root.iter("joint")}
    links = {link.get("name") for link in root.iter("link")}
    for arm in arms_of(name) or (None,):
        data = robot_data(name, arm)
        assert set(data.joints) <= joints and set(data.gripper) <= joints, (set(data.joints) | set(data.gripper)) - joints
        assert data.tool in links | joints


def test_kinova_has_continuous_joints_without_limits():
    model = _model("kinova")
    assert model.continuous.tolist() == [True, False, False, True, False, True]
    assert np.isinf(model.lower[model.continuous]).all() and np.isinf(model.upper[model.continuous]).all()
    q = np.full(6, 2.0)
    q[0] = 2.0 + 2 * math.pi  # a continuous joint's angle may leave [-pi, pi]: the same pose
    np.testing.assert_allclose(Kinematics(model).fk(q)[0], Kinematics(model).fk(np.full(6, 2.0))[0], atol=1e-12)
    _assert_chain_matches_pinocchio(model, q)


@settings(max_examples=15, deadline=None)
@given(fractions=st.lists(unit, min_size=8, max_size=8))
def test_a_prismatic_unaligned_joint_matches_pinocchio(fractions):
    # Panda's finger 2 moves along (0, -1, 0): pinocchio's PrismaticUnaligned
    model = load_urdf_arm(example_robot_data_file("panda_description/urdf/panda.urdf"), "panda_rightfinger")
    assert model.joint_names[-1] == "panda_finger_joint2" and model.n == 8
    _assert_chain_matches_pinocchio(model, _q(model, fractions))


URDF = """<robot name="odd">
  <link name="base"/><link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="continuous"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.3" rpy="0.1 0 0"/><axis xyz="0 0.6 0.8"/><limit effort="1" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0.2 0 0" rpy="0 0.3 0"/><axis xyz="1 1 0"/><limit lower="-1" upper="1.5" effort="1" velocity="{v}"/></joint>
  <joint name="j3" type="prismatic"><parent link="b"/><child link="c"/>
    <origin xyz="0 0.1 0"/><axis xyz="0 0 -1"/><limit lower="0" upper="0.2" effort="1" velocity="0.5"/></joint>
</robot>
"""


@settings(max_examples=25, deadline=None)
@given(fractions=st.lists(unit, min_size=3, max_size=3), offset=st.tuples(*[st.floats(-0.2, 0.2)] * 3))
def test_a_urdf_arm_with_unaligned_continuous_and_prismatic_joints(tmp_path_factory, fractions, offset):
    path = tmp_path_factory.mktemp("u") / "odd.urdf"
    path.write_text(URDF.format(v=1.0))
    model = load_urdf_arm(path, "c", tool_offset=offset)
    assert model.joint_names == ("j1", "j2", "j3") and model.continuous.tolist() == [True, False, False]
    _assert_chain_matches_pinocchio(model, _q(model, fractions))
    if any(offset):  # the tool point is the frame c moved by the offset in c's axes
        q = _q(model, fractions)
        p, _ = Kinematics(model).fk(q)
        full = pin.buildModelFromUrdf(str(path))
        data = full.createData()
        pin.framesForwardKinematics(full, data, np.array([math.cos(q[0]), math.sin(q[0]), q[1], q[2]]))
        c = data.oMf[full.getFrameId("c", pin.FrameType.BODY)]
        np.testing.assert_allclose(p, c.translation + c.rotation @ np.array(offset), atol=1e-12)


def test_a_urdf_arm_without_speed_limits_is_refused(tmp_path: Path):
    path = tmp_path / "odd.urdf"
    path.write_text(URDF.format(v=0.0))
    with pytest.raises(IKError, match="j2 needs a positive speed limit"):
        load_urdf_arm(path, "c")
    with pytest.raises(InputError, match="no frame 'tool'"):
        load_urdf_arm(path, "tool")
    with pytest.raises(InputError, match="no joint 'j9'"):
        load_urdf_arm(path, "c", joints=["j1", "j9"])


def test_a_joint_the_chain_cannot_drive_is_refused(tmp_path: Path):
    path = tmp_path / "planar.urdf"
    path.write_text(URDF.format(v=1.0).replace('type="prismatic"', 'type="planar"'))
    with pytest.raises(IKError, match="not JointModelPlanar"):
        load_urdf_arm(path, "c")


def test_an_unknown_robot_lists_the_known_ones():
    with pytest.raises(InputError, match="known robots: baxter, kinova, panda"):
        load_arm(None, "r2d2")
    with pytest.raises(InputError, match="'left' or 'right'"):
        load_arm("middle", "baxter")


@pytest.mark.parametrize("name", ROBOTS)
def test_the_tick_keeps_the_limits_and_reaches_a_target_on_every_arm(name):
    ik = ArmIK("left", robot=name)
    rng = np.random.default_rng(5)
    lo, hi = ik.model.sample_range()
    goal = np.clip(ik.q_neutral + rng.uniform(-0.3, 0.3, ik.n), lo, hi)
    p_goal, R_goal = ik.fk(goal)
    q, dt = ik.q_neutral.copy(), 0.01
    for _ in range(400):
        q_next = ik.step(q, p_goal, R_goal, dt=dt)
        assert np.all(q_next >= ik.lower - 1e-9) and np.all(q_next <= ik.upper + 1e-9)
        assert np.all(np.abs(q_next - q) <= ik.vmax * dt + 1e-9)
        q = q_next
    p, R = ik.fk(q)
    assert ik.stats.fallbacks == 0
    assert np.linalg.norm(p - p_goal) < 1e-4
    # a 5-joint arm keeps the approach axis of the rotation; the others the whole rotation
    axis_error = math.acos(min(1.0, float((R @ ik.model.approach) @ (R_goal @ ik.model.approach))))
    assert axis_error < 1e-2
    if ik.n >= 6:
        assert np.linalg.norm(pin.log3(R_goal @ R.T)) < 1e-2


@pytest.mark.parametrize("name", ["panda", "kinova", "so101"])
def test_the_full_solve_reaches_random_reachable_poses(name):
    ik = ArmIK("left", robot=name)
    lo, hi = ik.model.sample_range()
    ok = 0
    for q in np.random.default_rng(2).uniform(lo, hi, size=(20, ik.n)):
        res = ik.solve(*ik.fk(q), q0=ik.model.mid_range(), timeout=0.05)
        ok += res.success
        assert np.all(res.q >= ik.lower) and np.all(res.q <= ik.upper)
    assert ok >= 18


# -- the robot in the scene -------------------------------------------------------------

def _robot(text: str, filename: str):
    from afford.scene.reader import loads_scene

    return loads_scene(text, filename)[0].robot


@pytest.mark.parametrize("name", [r for r in ROBOTS if r != "baxter"])
def test_both_front_ends_accept_every_known_robot(name):
    yaml_robot = _robot(f"afford: 1\nscene: s\nrobot: {{name: {name}, actions: [grasp]}}\nobjects: []\n", "s.yaml")
    dsl_robot = _robot(f"afford 1\nscene s\nrobot {name} {{ actions [grasp] }}\n", "s.afford")
    assert yaml_robot == dsl_robot and yaml_robot.name == name and yaml_robot.arm == ""


def test_both_front_ends_refuse_an_unknown_robot_at_its_position_listing_the_known_ones():
    from afford.errors import SceneError

    known = ", ".join(ROBOTS)
    for text, filename, where in [
        ("afford: 1\nscene: s\nrobot: {name: pandas, actions: [grasp]}\nobjects: []\n", "s.yaml", "s.yaml:3:15"),
        ("afford 1\nscene s\n\nrobot pandas { actions [grasp] }\n", "s.afford", "s.afford:4:7"),
    ]:
        with pytest.raises(SceneError) as err:
            _robot(text, filename)
        message = str(err.value)
        assert f"{where}: unknown robot 'pandas': known robots are {known}" in message
        assert "did you mean 'panda'?" in message


def test_a_urdf_robot_reads_the_same_from_both_front_ends():
    yaml_text = ("afford: 1\nscene: s\nunits: {length: cm}\nrobot:\n  name: my_arm\n  urdf: arms/my_arm.urdf\n"
                 "  tool: tool-0\n  joints: [j1, j2]\n  tool_offset: [0, 0, 10]\n  actions: [grasp]\nobjects: []\n")
    dsl_text = ('afford 1\nscene s\nunits length cm\nrobot my_arm { urdf "arms/my_arm.urdf" tool tool-0 '
                "joints [j1, j2] tool_offset (0, 0, 10) actions [grasp] }\n")
    robot = _robot(yaml_text, "s.yaml")
    assert robot == _robot(dsl_text, "s.afford")
    assert (robot.urdf, robot.tool, robot.joints, robot.tool_offset) == ("arms/my_arm.urdf", "tool-0", ("j1", "j2"),
                                                                         (0.0, 0.0, 0.1))


# -- afford bench --only ik --robot ------------------------------------------------------

def test_bench_runs_trac_iks_protocol_on_a_named_arm(capsys):
    import json

    from afford.cli import cli
    from afford.cli.common import run_guarded

    code = run_guarded(cli, ["bench", "--only", "ik", "--robot", "so101", "--targets", "5", "--quick", "--json"])
    out = capsys.readouterr()
    assert code == 0, out.err
    pose = json.loads(out.out)["ik_robots"]["so101"]["pose"]
    assert pose["targets"] == 5 and pose["joints"] == 5 and 0.0 <= pose["success"] <= 1.0
    assert pose["tolerance"] == 1e-5 and pose["budget_ms"] == 5.0


@pytest.mark.parametrize("args, message", [
    (["--robot", "r2d2"], "unknown robot 'r2d2'; known robots: baxter, kinova"),
    (["--targets", "10"], "give --robot NAME too"),
])
def test_bench_refuses_an_unknown_robot_and_targets_alone(capsys, args, message):
    from afford.cli import cli
    from afford.cli.common import run_guarded

    code = run_guarded(cli, ["bench", "--only", "ik", *args])
    assert code == 2 and message in capsys.readouterr().err


def test_the_schema_takes_a_known_robot_or_a_urdf_and_refuses_a_robot_with_neither():
    import jsonschema

    from afford.scene.schema import scene_schema

    validator = jsonschema.Draft202012Validator(scene_schema())

    def valid(robot: dict) -> bool:
        return validator.is_valid({"afford": 1, "scene": "s", "robot": {**robot, "actions": ["grasp"]}, "objects": []})

    assert valid({"name": "panda"}) and valid({"urdf": "a.urdf", "tool": "tool0", "joints": ["j1"],
                                               "tool_offset": [0, 0, 0.1]})
    assert not valid({}) and not valid({"urdf": "a.urdf"}) and not valid({"name": "panda", "arm": "middle"})
    assert "panda" in scene_schema()["properties"]["robot"]["properties"]["name"]["description"]


@pytest.mark.parametrize("name", ["so100", "so101"])
def test_a_five_joint_arm_holds_the_position_when_the_axis_is_out_of_reach(name):
    ik = ArmIK(robot=name)
    p0, _ = ik.fk(ik.q_neutral)
    for target in p0 + np.random.default_rng(1).uniform(-0.05, 0.05, size=(3, 3)):
        q = ik.q_neutral.copy()
        for _ in range(600):  # the default task: the approach axis straight down, which these arms cannot give here
            q = ik.step(q, target)
        p, R = ik.fk(q)
        assert np.linalg.norm(p - target) < 1e-5  # the orientation is worked in the position's null space
        assert (R @ ik.model.approach)[2] > -0.99  # the axis task was indeed out of reach


def test_a_specs_robot_model_is_checked_like_the_scenes_urdf():
    """supervisor.json's robot_model is read as the scene's robot.urdf was: a path inside the
    scene's folder, no arm beside it, a known robot's arm one of its arms."""
    from afford.errors import DataError
    from afford.spec.supervisor_spec import SupervisorSpec

    base = {"format": 1, "initial": "FREE_MOTION", "objects": [],
            "states": [{"name": "FREE_MOTION", "kind": "free_motion"}], "transitions": []}
    ok = SupervisorSpec.from_dict({**base, "robot": "robot", "arm": "",
                                   "robot_model": {"urdf": "arms/a.urdf", "tool": "tool0", "joints": None,
                                                   "tool_offset": [0, 0, 0.1]}})
    assert ok.robot_model is not None and ok.robot_model.tool_offset == (0.0, 0.0, 0.1)
    assert SupervisorSpec.from_dict(ok.to_dict()).robot_model == ok.robot_model
    for urdf in ("../a.urdf", "/etc/a.urdf", "c:a.urdf", 'a".urdf', "a\\..\\b.urdf"):
        with pytest.raises(DataError, match="inside the scene's folder"):
            SupervisorSpec.from_dict({**base, "robot": "robot", "arm": "", "robot_model": {"urdf": urdf, "tool": "t"}})
    with pytest.raises(DataError, match="give no arm"):
        SupervisorSpec.from_dict({**base, "robot": "robot", "arm": "left", "robot_model": {"urdf": "a.urdf", "tool": "t"}})
    with pytest.raises(DataError, match="give no arm"):
        SupervisorSpec.from_dict({**base, "robot": "panda", "arm": "left"})
    with pytest.raises(DataError, match="not a robot afford knows"):
        SupervisorSpec.from_dict({**base, "robot": "robot", "arm": ""})
    assert SupervisorSpec.from_dict({**base, "robot": "baxter"}).arm == "left"
