"""What the world builder needs to know of an arm: its URDF, arm joints, tool frame, fingers.

Plain data; `description_for(robot, arm)` makes it from a robot's data file (afford/robots/)
and its URDF, for any robot that has gripper joints.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from afford.errors import DataError


@dataclass(frozen=True)
class RobotDescription:
    """One arm of a robot, as the physics world drives it.

    Attributes:
        urdf: the URDF file; `package://NAME/...` mesh paths are resolved under `package_root`.
        arm_joints: the driven arm joints, base to wrist (the supervisor's q order).
        tool_frame: the link whose origin the supervisor's end effector is.
        fingers: the finger joints, each with its (open, closed) positions [m or rad].
        package_root: the folder holding the `package://` packages (its parent for NAME).
        kp: position gains of the arm joints [N·m/rad], one per joint.
        finger_kp, finger_force: the finger actuators' gain [N/m] and force limit [N].
        finger_speed: the fingers' commanded speed [m/s]: a target moving faster is rate-limited.
    """

    urdf: Path
    arm_joints: tuple[str, ...]
    tool_frame: str
    fingers: tuple[tuple[str, float, float], ...]
    package_root: Path
    kp: tuple[float, ...]
    finger_kp: float = 2000.0
    finger_force: float = 20.0
    finger_speed: float = 0.1


SATURATION = 0.02  # [rad or m]: an arm servo reaches the joint's effort limit at this error
FINGER_FORCE = 20.0  # [N or N·m] at most, the URDF's effort if lower
FINGER_SATURATION = 0.01  # [m or rad]: the finger servo's gain is its force over this


def description_for(robot: str, arm: str | None = None) -> RobotDescription:
    """The physics description of a known robot's arm, from its data file (afford/robots/) and URDF.

    The arm joints, tool frame and gripper joints are the data file's; each arm servo's gain is
    the URDF's effort over SATURATION; each finger opens to the end of its URDF range farther
    from zero and closes to the other end.

    Raises:
        InputError: an unknown robot or arm; DataError: a URDF that lacks a joint the data
            file names or its effort and limits.
    """
    from afford.ik.robot import example_robot_data_file
    from afford.robots import arms_of, robot_data

    data = robot_data(robot, arm if arms_of(robot) else None)
    urdf = example_robot_data_file(data.urdf)
    limits = _joint_limits(urdf)
    missing = [j for j in data.joints if j not in limits]
    missing += [j for j in data.gripper if not all(map(math.isfinite, limits.get(j, (math.nan,) * 2)[:2]))]
    if missing:
        raise DataError(f"the URDF gives no effort (arm joints) or range (gripper joints) of {', '.join(missing)}",
                        file=str(urdf))
    fingers = []
    finger_force = FINGER_FORCE
    for j in data.gripper:
        lower, upper, effort = limits[j]
        opened, closed = (upper, lower) if abs(upper) >= abs(lower) else (lower, upper)
        fingers.append((j, opened, closed))
        finger_force = min(finger_force, effort)
    # share/example-robot-data/robots/...: package://example-robot-data/... resolves under share
    share = next((p.parent for p in urdf.parents if p.name == "example-robot-data"), urdf.parent)
    return RobotDescription(
        urdf=urdf, arm_joints=data.joints, tool_frame=data.tool, fingers=tuple(fingers), package_root=share,
        kp=tuple(limits[j][2] / SATURATION for j in data.joints),
        finger_kp=finger_force / FINGER_SATURATION, finger_force=finger_force)


def _joint_limits(urdf: Path) -> dict[str, tuple[float, float, float]]:
    """Joint name -> (lower, upper, effort) of each moving joint of the URDF with an effort limit
    (a continuous joint's lower and upper are NaN)."""
    import xml.etree.ElementTree as ET

    try:
        root = ET.parse(urdf).getroot()
    except (OSError, ET.ParseError) as e:
        raise DataError(f"cannot read this URDF ({e})", file=str(urdf)) from None
    out = {}
    for joint in root.iter("joint"):
        lim = joint.find("limit")
        if lim is None or joint.get("type") not in ("revolute", "prismatic", "continuous"):
            continue
        try:
            out[str(joint.get("name"))] = (float(lim.get("lower", "nan")), float(lim.get("upper", "nan")),
                                           float(lim.get("effort", "nan")))
        except ValueError:
            continue
    return {k: v for k, v in out.items() if math.isfinite(v[2]) and v[2] > 0}
