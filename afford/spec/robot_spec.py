"""The robot a supervisor drives, as supervisor.json says it: a known robot's name and arm, or a URDF.

A known robot (afford/robots/) needs only `robot` and `arm` ("" on a one-armed robot); a robot
given by its URDF also carries `robot_model`: the URDF's path relative to the scene file, the
tool frame, the arm's joints (null: every joint before the tool) and the tool offset [m].
Files written before any other arm ran name afford.robots.DEFAULT_ROBOT or no robot at all.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

from afford.errors import InputError
from afford.robots import DEFAULT_ROBOT, MAX_ARM_JOINTS, arms_of, known_robots
from afford.untrusted.describe import describe
from afford.untrusted.folder_path import inside_folder

MAX_PATH = 1024  # characters of a URDF path
MAX_NAME = 128  # characters of a joint or frame name
MODEL_FIELDS = ("urdf", "tool", "joints", "tool_offset")


@dataclass(frozen=True, slots=True)
class RobotModelSpec:
    """A robot given by its URDF: the file (relative to the scene), the tool, the joints, the tool offset [m]."""

    urdf: str
    tool: str
    joints: tuple[str, ...] | None = None
    tool_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def to_dict(self) -> dict[str, Any]:
        return {"urdf": self.urdf, "tool": self.tool, "joints": None if self.joints is None else list(self.joints),
                "tool_offset": list(self.tool_offset)}


def read_robot_model(v: Any) -> RobotModelSpec | None:
    """supervisor.json's `robot_model` (None when absent), every field checked.

    Raises:
        ValueError: a field of the wrong type or size, or a path that leaves the scene's folder.
    """
    if v is None:
        return None
    if not isinstance(v, Mapping) or set(v) - set(MODEL_FIELDS):
        raise ValueError(f"robot_model must be an object with the fields {', '.join(MODEL_FIELDS)}; found {describe(v)}")
    urdf = _name(v.get("urdf"), "robot_model.urdf", MAX_PATH)
    if not inside_folder(urdf):
        raise ValueError(f"robot_model.urdf {urdf!r} must be a path inside the scene's folder")
    joints = v.get("joints")
    if joints is not None:
        if not isinstance(joints, list) or not 0 < len(joints) <= MAX_ARM_JOINTS:
            raise ValueError(f"robot_model.joints must be a list of 1 to {MAX_ARM_JOINTS} names; found {describe(joints)}")
        joints = tuple(_name(j, "a name in robot_model.joints", MAX_NAME) for j in joints)
    offset = v.get("tool_offset", [0.0, 0.0, 0.0])
    if (not isinstance(offset, list) or len(offset) != 3
            or not all(isinstance(a, (int, float)) and not isinstance(a, bool) and math.isfinite(a) and abs(a) <= 10
                       for a in offset)):
        raise ValueError(f"robot_model.tool_offset must be 3 finite lengths within 10 m; found {describe(offset)}")
    x, y, z = (float(a) for a in offset)
    return RobotModelSpec(urdf, _name(v.get("tool"), "robot_model.tool", MAX_NAME), joints, (x, y, z))


def check_robot_arm(robot: str, arm: Any, model: RobotModelSpec | None) -> str:
    """The arm, checked against the robot: one of a two-armed robot's, "" on a one-armed robot or a URDF.

    A spec without a robot name is DEFAULT_ROBOT's (the only robot of the first files).

    Raises:
        ValueError: an arm the robot does not have, or a robot afford does not know and no robot_model.
    """
    if model is not None:
        if arm not in ("", None):
            raise ValueError(f"a robot given by its URDF has one arm: give no arm (not {describe(arm)})")
        return ""
    name = robot or DEFAULT_ROBOT
    if name not in known_robots():
        raise ValueError(f"robot {describe(robot)} is not a robot afford knows ({', '.join(known_robots())}) "
                         "and the spec has no robot_model")
    arms = arms_of(name)
    if not arms:
        if arm not in ("", None):
            raise ValueError(f"robot {name} has one arm: give no arm (not {describe(arm)})")
        return ""
    arm = arms[0] if arm is None else arm
    if arm not in arms:
        raise ValueError(f"robot {name}'s arm must be {' or '.join(repr(a) for a in arms)}; found {describe(arm)}")
    return str(arm)


def checked_arm(robot: str, arm: Any, model: RobotModelSpec | None) -> str:
    """`check_robot_arm` for a caller's argument (not a file's field): InputError when wrong."""
    try:
        return check_robot_arm(robot, arm, model)
    except ValueError as e:
        raise InputError(str(e)) from None


def _name(v: Any, what: str, limit: int) -> str:
    if not isinstance(v, str) or not v or len(v) > limit or any(ord(c) < 32 for c in v):
        raise ValueError(f"{what} must be a name of 1 to {limit} printable characters; found {describe(v)}")
    return v
