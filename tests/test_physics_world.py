"""The physics world built from a scene: robot from its URDF, objects from their shapes, ground."""

from __future__ import annotations

import numpy as np
import pytest

import afford
from afford.errors import DataError
from afford.physics.mesh_cache import readable_mesh
from afford.physics.robot_description import description_for
from afford.physics.world import build_world

SCENE = """afford 1
scene w
units length cm
physics ground -5
robot baxter { actions [grasp] }
object lid at (70, 0, -5) { shape cylinder radius 2 height 8 offset (0, 0, 4) mass 0.25 slot grasp }
object pot at (80, 25, -5) { shape box size (16, 16, 12) offset (0, 0, 6) fixed }
object ball at (60, 30, -3) { shape sphere radius 2 }
object mark at (50, 0, 0) { slot grasp }
"""


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    scene = afford.loads_scene(SCENE, "w.afford")[0]
    return build_world(scene, description_for("baxter"), mesh_cache=tmp_path_factory.mktemp("meshes"))


def test_each_shaped_object_is_a_body_free_or_fixed_and_the_rest_take_no_part(world):
    import mujoco

    m = world.model
    assert world.objects == ("lid", "ball") and world.fixed == ("pot",)
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "obj:mark") == -1
    free = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt)
            if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
    assert free == ["obj:lid", "obj:ball"]
    lid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "obj:lid")
    ball = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "obj:ball")
    assert m.body_mass[lid] == pytest.approx(0.25)
    # no mass: the default density times the sphere's volume
    assert m.body_mass[ball] == pytest.approx(500.0 * 4 / 3 * np.pi * 0.02 ** 3, rel=1e-6)
    ground = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "ground")
    assert m.geom_pos[ground][2] == pytest.approx(-0.05)


def test_only_the_arm_and_its_fingers_move_each_driven_and_gravity_compensated(world):
    import mujoco

    m = world.model
    robot = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt)
             if m.jnt_type[j] != mujoco.mjtJoint.mjJNT_FREE]
    fingers = [f for f, _, _ in world.robot.fingers]
    assert robot == [*world.robot.arm_joints, *fingers]
    acts = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, a) for a in range(m.nu)]
    assert acts == robot
    assert m.neq == 0  # the fingers' mimic coupling is replaced by a servo on each
    arm_bodies = [m.jnt_bodyid[j] for j in range(m.njnt) if m.jnt_type[j] != mujoco.mjtJoint.mjJNT_FREE]
    assert all(m.body_gravcomp[b] == 1.0 for b in arm_bodies)


def test_a_collada_mesh_is_converted_once_and_an_stl_is_used_as_it_is(tmp_path):
    import trimesh

    dae = tmp_path / "box.dae"
    trimesh.creation.box((0.1, 0.2, 0.3)).export(str(dae))
    cache = tmp_path / "cache"
    out = readable_mesh(dae, cache)
    assert out.suffix == ".stl" and out.parent == cache
    assert trimesh.load(str(out)).extents == pytest.approx([0.1, 0.2, 0.3])
    stamp = out.stat().st_mtime_ns
    assert readable_mesh(dae, cache) == out and out.stat().st_mtime_ns == stamp  # not converted again
    assert readable_mesh(out, cache) == out
    with pytest.raises(DataError, match="cannot read the collision mesh"):
        readable_mesh(tmp_path / "missing.dae", cache)


@pytest.mark.slow
def test_the_bench_section_measures_the_kitchen_world_and_reports_it():
    from afford.bench import physics_timing

    result = physics_timing.run(quick=True)
    p = result["physics"]
    assert p["build_s"]["cold"] > 0 and p["rtf_physics"] > 0 and p["rtf_replay"] > 0
    assert p["replay_s"] > 10  # the whole kitchen recording was replayed
    labels = [label for label, _ in physics_timing.table(result)]
    assert labels == ["physics world build (kitchen)", "physics real-time factor"]


def test_a_mesh_shape_is_a_body_of_its_file_and_a_broken_file_is_a_data_error(tmp_path):
    import mujoco
    import trimesh

    trimesh.creation.box((0.04, 0.04, 0.1)).export(str(tmp_path / "handle.stl"))
    (tmp_path / "broken.stl").write_bytes(b"solid nothing\nendsolid\n")
    text = SCENE.split("object lid")[0] + 'object cup at (70, 0, 0) { shape mesh file "%s" scale 1 mass 0.1 }\n'
    scene = afford.loads_scene(text % "handle.stl", "m.afford")[0]
    world = build_world(scene, description_for("baxter", "right"), base_dir=tmp_path, mesh_cache=tmp_path / "cache")
    m = world.model
    cup = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "obj:cup")
    assert world.objects == ("cup",) and m.body_mass[cup] == pytest.approx(0.1)
    assert world.robot.arm_joints[0] == "right_s0"
    with pytest.raises(DataError):
        build_world(afford.loads_scene(text % "broken.stl", "m.afford")[0], description_for("baxter", "right"),
                    base_dir=tmp_path, mesh_cache=tmp_path / "cache")


def test_an_unwritable_cache_is_a_data_error_that_says_what_to_do(tmp_path):
    import trimesh

    dae = tmp_path / "box.dae"
    trimesh.creation.box((0.1, 0.1, 0.1)).export(str(dae))
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(DataError, match="set XDG_CACHE_HOME to another folder"):
        readable_mesh(dae, blocker / "cache")


def _bare_scene(robot: str):
    text = (f"afford 1\nscene s\nrobot {robot} {{ actions [grasp] }}\n"
            "object box at (0.3, 0, 0) { shape box size (0.04, 0.04, 0.04) offset (0, 0, 0.02) slot grasp }\n")
    return afford.loads_scene(text, "s.afford")[0]


def _holds_home(robot: str) -> float:
    from afford.physics.step import PhysicsArm
    from afford.robots import robot_data

    data = robot_data(robot, "left" if robot == "baxter" else None)
    world = build_world(_bare_scene(robot), description_for(robot, data.arm or None))
    assert world.robot.arm_joints == data.joints and world.robot.tool_frame == data.tool
    assert [f for f, _, _ in world.robot.fingers] == list(data.gripper)
    home = np.array(data.home)
    arm = PhysicsArm(world, home)
    for _ in range(50):  # half a second holding home, the gripper closing
        m = arm.step(home, 1.0)
    return float(np.abs(m.q - home).max())


def test_an_arm_without_a_gripper_is_a_bare_arm_that_holds_its_posture():
    assert _holds_home("ur5") < 1e-3


@pytest.mark.slow  # ten URDFs imported, some with many meshes
def test_every_known_robot_has_a_physics_world_that_holds_its_home():
    from afford.robots import known_robots

    drift = {name: _holds_home(name) for name in known_robots()}
    assert max(drift.values()) < 1e-3, drift
