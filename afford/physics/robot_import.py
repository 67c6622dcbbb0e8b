"""A robot's URDF into a MuJoCo spec: package:// resolved, collision meshes readable, joints
not driven removed, actuators added (MuJoCo's URDF import makes none), gravity compensated."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from afford.errors import DataError
from afford.physics.contact import ARMATURE, robot_geom
from afford.physics.mesh_cache import readable_mesh
from afford.physics.robot_description import RobotDescription

PACKAGE = "package://"
# the fingers' end stops, stiffer than MuJoCo's default (0.02 s): a wide object the fingers
# come down on must not push them open past their stroke
FINGER_LIMIT_SOLREF = (0.004, 1.0)
# and harder than MuJoCo's default impedance (0.9, 0.95, 0.001): an arm pressing down with a
# Panda's joint torques otherwise wedges its fingers millimetres past their stroke
FINGER_LIMIT_SOLIMP = (0.99, 0.999, 0.0005, 0.5, 2.0)


def resolve_mesh_path(file: str, urdf: Path, package_root: Path) -> Path:
    """A URDF mesh reference as a file: `package://pkg/...` under package_root, else beside the URDF."""
    if file.startswith(PACKAGE):
        return package_root / file[len(PACKAGE):]
    path = Path(file)
    return path if path.is_absolute() else urdf.parent / path


def robot_spec(robot: RobotDescription, mesh_cache: Path | None = None) -> Any:
    """The robot as an MjSpec: only its arm and finger joints move, each with a position servo."""
    import mujoco

    try:
        spec = mujoco.MjSpec.from_file(str(robot.urdf))
    except Exception as e:
        raise DataError(f"MuJoCo cannot read this URDF ({e})", file=str(robot.urdf)) from None
    spec.compiler.fusestatic = False  # keeps the tool frame's link a body
    spec.compiler.discardvisual = True
    for mesh in spec.meshes:
        mesh.file = str(readable_mesh(resolve_mesh_path(mesh.file, robot.urdf, robot.package_root), mesh_cache))
    fingers = [name for name, _, _ in robot.fingers]
    moving = set(robot.arm_joints) | set(fingers)
    missing = sorted(moving - {j.name for j in spec.joints})
    if missing:
        raise DataError(f"the URDF has no joint {', '.join(missing)}", file=str(robot.urdf))
    # every finger is driven on its own, so mimic couplings (soft equalities) go
    for eq in list(spec.equalities):
        spec.delete(eq)
    for joint in list(spec.joints):
        if joint.name not in moving:
            spec.delete(joint)  # the other arm, the head: welded where the URDF puts them
    for body in spec.bodies:
        body.gravcomp = 1.0
    for geom in spec.geoms:
        robot_geom(geom)
    for name, kp in zip(robot.arm_joints, robot.kp):
        joint = spec.joint(name)
        joint.armature = ARMATURE
        _position_servo(spec, name, kp, 0.1 * kp, joint.actfrcrange if joint.actfrclimited else None)
    for name, _, _ in robot.fingers:
        spec.joint(name).solref_limit = FINGER_LIMIT_SOLREF
        spec.joint(name).solimp_limit = FINGER_LIMIT_SOLIMP
        _position_servo(spec, name, robot.finger_kp, 0.05 * robot.finger_kp, (-robot.finger_force, robot.finger_force))
    tool = spec.body(robot.tool_frame)
    if tool is None:
        raise DataError(f"the URDF has no link {robot.tool_frame}", file=str(robot.urdf))
    tool.add_site(name="tool")
    return spec


def _position_servo(spec: Any, joint: str, kp: float, kv: float, force: Any) -> None:
    import mujoco

    act = spec.add_actuator(name=joint, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT)
    act.set_to_position(kp=kp, kv=kv)
    if force is not None:
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [float(force[0]), float(force[1])]
