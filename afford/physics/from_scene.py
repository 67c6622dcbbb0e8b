"""The physics of `afford simulate --physics`: a scene file's world for the arm the supervisor drives."""

from __future__ import annotations

from pathlib import Path

from afford.errors import InputError
from afford.physics.feedback import MeasuredWorld
from afford.physics.robot_description import description_for
from afford.physics.step import PhysicsArm
from afford.physics.world import build_world


def physics_for(scene_file: Path, arm: str | None = None, dt: float = 0.01) -> MeasuredWorld:
    """The scene's world (its robot, shaped objects, ground) in MuJoCo, ready for the replay loop.

    arm: the arm of a two-armed robot (default the scene's); a one-armed robot's is ignored.
    Raises InputError when the file is not a scene (compiled artefacts carry no shapes), and
    DataError when the scene's robot's files cannot be read.
    """
    from afford.scene.reader import DSL_SUFFIXES, YAML_SUFFIXES, load_scene

    if scene_file.suffix.lower() not in YAML_SUFFIXES + DSL_SUFFIXES:
        raise InputError(f"the physics needs the scene file (.yaml, .afford), which has the objects' shapes; "
                         f"{scene_file.name} is not one")
    from afford.robots import arms_of

    scene = load_scene(scene_file)
    name = scene.robot.name
    side = (arm or scene.robot.arm) if arms_of(name) else None
    world = build_world(scene, description_for(name, side), base_dir=scene_file.parent)
    return MeasuredWorld(PhysicsArm(world, q0=None, dt=dt))
