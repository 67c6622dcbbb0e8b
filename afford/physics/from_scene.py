"""The physics of `afford simulate --physics`: a scene file's world for the arm the supervisor drives."""

from __future__ import annotations

from pathlib import Path

from afford.errors import InputError
from afford.physics.feedback import MeasuredWorld
from afford.physics.robot_description import baxter
from afford.physics.step import PhysicsArm
from afford.physics.world import build_world


def physics_for(scene_file: Path, arm: str, dt: float = 0.01) -> MeasuredWorld:
    """The scene's world (robot, shaped objects, ground) in MuJoCo, ready for the replay loop.

    Raises InputError when the file is not a scene (compiled artefacts carry no shapes) or
    the scene's robot has no physics model.
    """
    from afford.scene.reader import DSL_SUFFIXES, YAML_SUFFIXES, load_scene

    if scene_file.suffix.lower() not in YAML_SUFFIXES + DSL_SUFFIXES:
        raise InputError(f"the physics needs the scene file (.yaml, .afford), which has the objects' shapes; "
                         f"{scene_file.name} is not one")
    scene = load_scene(scene_file)
    if scene.robot.name != "baxter":
        raise InputError(f"the physics knows the robot baxter only; the scene's robot is {scene.robot.name}")
    world = build_world(scene, baxter(arm), base_dir=scene_file.parent)
    return MeasuredWorld(PhysicsArm(world, q0=None, dt=dt))
