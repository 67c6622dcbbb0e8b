"""The scene's world in MuJoCo: the robot from its URDF, each object with a `shape` a free
(or, with `fixed: true`, a static) body, and a ground plane.

Objects without a shape take no part in the physics: their fixtures stay where the scene
puts them. Masses are the scene's `mass`, else DEFAULT_DENSITY times the shape's volume.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from afford.errors import DataError
from afford.physics.contact import DEFAULT_DENSITY, apply_options, object_geom
from afford.physics.robot_description import RobotDescription
from afford.physics.robot_import import robot_spec


@dataclass(frozen=True)
class World:
    """A compiled world: MuJoCo's model and the names the physics step reads it by.

    Attributes:
        model: the mujoco.MjModel.
        robot: the description it was built from.
        objects: the names of the objects that are free bodies (they move), scene order.
        fixed: the names of the static objects.
        ground: the ground plane's height in the robot base frame [m].
    """

    model: Any
    robot: RobotDescription
    objects: tuple[str, ...]
    fixed: tuple[str, ...]
    ground: float


def build_world(scene: Any, robot: RobotDescription, base_dir: Path | None = None,
                mesh_cache: Path | None = None) -> World:
    """Compile `scene` (an afford.scene.model.Scene) with `robot` into a MuJoCo world.

    base_dir is the folder of a mesh shape's `file` (the scene file's folder).
    Raises DataError when the robot's files cannot be read or the model does not compile.
    """
    import mujoco

    spec = robot_spec(robot, mesh_cache)
    apply_options(spec)
    ground = float(scene.physics.ground) if getattr(scene, "physics", None) is not None else 0.0
    plane = spec.worldbody.add_geom(name="ground", type=mujoco.mjtGeom.mjGEOM_PLANE,
                                    size=[0, 0, 0.05], pos=[0, 0, ground])
    object_geom(plane)
    moving, fixed = [], []
    for obj in scene.objects:
        if obj.shape is None:
            continue
        body = spec.worldbody.add_body(name=f"obj:{obj.name}", pos=list(obj.pose.position),
                                       quat=_wxyz(obj.pose.rotation()))
        geom = _add_shape(spec, body, obj, base_dir)
        object_geom(geom)
        if obj.fixed:
            fixed.append(obj.name)
            continue
        body.add_freejoint(name=f"obj:{obj.name}")
        if obj.mass is not None:
            geom.mass = float(obj.mass)
        else:
            geom.density = DEFAULT_DENSITY
        moving.append(obj.name)
    try:
        model = spec.compile()
    except Exception as e:
        raise DataError(f"the physics world does not compile: {e}") from None
    return World(model=model, robot=robot, objects=tuple(moving), fixed=tuple(fixed), ground=ground)


def _add_shape(spec: Any, body: Any, obj: Any, base_dir: Path | None) -> Any:
    import mujoco

    shape = obj.shape
    pos = list(shape.offset)
    if shape.kind == "box":
        return body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[s / 2 for s in shape.size], pos=pos)
    if shape.kind == "cylinder":
        return body.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[shape.radius, shape.height / 2, 0], pos=pos)
    if shape.kind == "sphere":
        return body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[shape.radius, 0, 0], pos=pos)
    from afford.viewer.object_shapes import load_mesh

    mesh = load_mesh(shape.file, base_dir, shape.scale)  # bounded and checked there
    name = f"mesh:{obj.name}"
    spec.add_mesh(name=name, uservert=np.asarray(mesh.vertices, dtype=float).ravel().tolist(),
                  userface=np.asarray(mesh.faces, dtype=int).ravel().tolist())
    return body.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=name, pos=pos)


def _wxyz(R: np.ndarray) -> list[float]:
    import mujoco

    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.asarray(R, dtype=float).ravel())
    return [float(x) for x in q]
