"""The arm a supervisor spec names, as an ArmModel: a known robot's (by name and arm) or a URDF's."""

from __future__ import annotations

from pathlib import Path

from afford.errors import InputError
from afford.ik.robot import ArmModel, load_arm, load_urdf_arm
from afford.robots import DEFAULT_ROBOT, arms_of
from afford.spec.robot_spec import checked_arm
from afford.spec.supervisor_spec import SupervisorSpec


def arm_model_of(spec: SupervisorSpec, arm: str | None = None) -> ArmModel:
    """The spec's arm (or `arm`, another arm of the same two-armed robot) as a reduced model.

    A URDF's path is relative to the scene file the spec was compiled from (its `source`), or to
    the working folder when the spec has none.

    Raises:
        InputError: an arm the robot does not have, a URDF that cannot be read or lacks the frames.
        IKError: a URDF whose joints the chain does not handle.
    """
    if arm is not None:
        arm = checked_arm(spec.robot, arm, spec.robot_model)
    m = spec.robot_model
    if m is not None:
        path = (Path(spec.source).parent if spec.source else Path()) / m.urdf
        if not path.is_file():
            raise InputError(f"robot_model.urdf {m.urdf!r} is relative to the scene {spec.source or '(none)'}, and "
                             f"{path} is no file: run from the folder the scene was compiled from, or give the scene")
        return load_urdf_arm(path, m.tool, m.joints, m.tool_offset)
    name = spec.robot or DEFAULT_ROBOT
    if not arms_of(name):
        return load_arm(None, name)
    return load_arm(arm or spec.arm, name)

