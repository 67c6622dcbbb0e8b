"""The viewer replays a physics log with the objects where, and as turned as, they were measured."""

from __future__ import annotations

import numpy as np
import pytest

from afford.physics.from_scene import physics_for
from afford.runtime.load import load_spec
from afford.sim.logged_poses import read_logged_poses
from afford.sim.operator_csv import read_operator
from afford.sim.replay import simulate
from afford.viewer.fixture_mesh import rotation_wxyz
from afford.viewer.log_track import read_log
from afford.viewer.world import World

SCENE = "scenes/kitchen_physics.yaml"
OPERATOR = "scenes/recordings/kitchen_operator.csv"


@pytest.fixture(scope="module")
def physics_log(tmp_path_factory):
    from pathlib import Path

    log = tmp_path_factory.mktemp("view") / "physics.csv"
    simulate(SCENE, read_operator(OPERATOR), log=log, physics=physics_for(Path(SCENE), "left"))
    return log


@pytest.fixture(scope="module")
def frames(physics_log):
    world = World(load_spec(SCENE))
    track = read_log(physics_log)
    return world, track, world.frames(track, read_logged_poses(physics_log))


def test_each_frame_puts_the_measured_objects_where_the_log_measured_them(frames, physics_log):
    world, track, fs = frames
    poses = read_logged_poses(physics_log)
    assert len(fs) == len(track) == len(poses)
    for k in (0, len(fs) // 2, len(fs) - 1):
        assert set(fs[k].poses) == {"lid", "scoop"}  # the free objects; the fixed pot is not logged
        assert np.allclose(fs[k].objects["lid"], poses[k]["lid"][:3, 3])
        assert np.allclose(fs[k].poses["lid"], poses[k]["lid"])
    # the kitchen recording puts the lid on the pot: the last frame shows it there, not where the
    # kinematic rule (held offset kept) would have left it
    kinematic = world.frames(track)[-1].objects["lid"]
    last = fs[-1].objects["lid"]
    assert abs(last[2] - 0.07) < 0.01 and np.linalg.norm(last[:2] - [0.80, 0.25]) < 0.03
    assert np.linalg.norm(kinematic - last) > 1e-3
    assert np.allclose(fs[-1].objects["pot"], world.nominal["pot"][:3, 3])


def test_a_fixture_turns_with_its_objects_measured_pose(frames):
    world, _, fs = frames
    f = fs[0]
    tilted = np.eye(4)
    c, s = np.cos(0.4), np.sin(0.4)
    tilted[:3, :3] = [[1, 0, 0], [0, c, -s], [0, s, c]]
    tilted[:3, 3] = [0.7, -0.05, -0.05]
    key = next(k for k, slot in world.slots.items() if slot.node == "lid")
    c_lid = world.fixture(key, f.objects, {"lid": tilted})
    assert np.allclose(c_lid.axis, tilted[:3, :3] @ [0, 0, 1])
    assert np.allclose(world.fixture(key, f.objects).axis, [0, 0, 1])  # without a pose: as the scene has it


def test_the_scene_view_draws_the_lid_at_its_measured_pose(frames):
    from afford.viewer.app import Viewer, scene_shapes

    world, _, fs = frames
    shapes, base = scene_shapes(SCENE)
    viewer = Viewer(world, "physics", shapes, base, robot=False, port=8231)
    try:
        for f in (fs[len(fs) // 2], fs[-1]):
            viewer.show(f)
            handle = viewer.view._objects["lid"]
            assert np.allclose(handle.position, f.poses["lid"][:3, 3], atol=1e-6)
            assert np.allclose(np.abs(handle.wxyz @ rotation_wxyz(f.poses["lid"][:3, :3])), 1.0, atol=1e-6)
    finally:
        viewer.stop()


def test_measured_poses_of_an_object_the_scene_lacks_are_refused(frames, physics_log):
    from afford.errors import DataError

    world, track, _ = frames
    poses = read_logged_poses(physics_log)
    renamed = [{"spoon" if n == "scoop" else n: T for n, T in row.items()} for row in poses]
    with pytest.raises(DataError, match="spoon"):
        world.frames(track, renamed)
    with pytest.raises(DataError, match="rows of measured poses"):
        world.frames(track, poses[:-1])
