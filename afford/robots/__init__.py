"""The robots afford knows by name: one data file each (`<name>.yaml` here), read without pinocchio.

A file names an `example-robot-data` URDF, the arm's joints (base to tool), the tool frame (and an
offset from it), the tool axis that points into the object, a home posture, the gripper's joints,
limits that override the URDF's placeholders, a bound of its reach from the base [m], the ROS
messages it is driven by (`ros`: `baxter`, its SDK's own; by default `controller`, ROS's usual
controller topics: afford.live.ros_topics), and where each number comes from (`sources`).
A two-armed robot lists `arms`; its names hold `{arm}` (or `{a}`, the arm's first letter, as in
Baxter's `l_gripper_l_finger_joint`) and `mirror` gives the other arm's home.
"""

from __future__ import annotations

import functools
import importlib.resources
import math
from dataclasses import dataclass, field
from typing import Any

import yaml

from afford.errors import InputError

FIELDS = ("description", "urdf", "arms", "joints", "tool", "tool_offset", "approach", "home", "mirror",
          "gripper", "limits", "reach", "trac_ik", "ros", "sources")
REQUIRED = ("description", "urdf", "joints", "tool", "approach", "home", "sources")
LIMIT_KINDS = ("lower", "upper", "velocity")
ROS_PROTOCOLS = ("baxter", "controller")  # afford.live.ros_topics.PROTOCOLS
MAX_ARM_JOINTS = 32  # an arm's joints, base to tool (a scene's `joints`, a URDF's chain)
DEFAULT_ROBOT = "baxter"  # the paper's: the robot of a spec that names none, and of ArmIK by default


@dataclass(frozen=True)
class RobotData:
    """One robot's data file, resolved for one arm.

    Attributes:
        name: the robot's name in a scene (`robot.name`).
        arm: the arm on a two-armed robot ("left", "right"), else "".
        urdf: the URDF's path inside example-robot-data's `robots/` folder.
        joints: the arm's joints, base to tool.
        tool: the tool frame's name; tool_offset [m] moves the tool point in that frame.
        approach: the unit tool axis (tool frame) that points into the object on an approach.
        home: the start posture [rad or m], one per joint.
        gripper: the gripper's joints (not driven by the IK).
        limits: per joint name, overrides of "lower", "upper" [rad or m], "velocity" [rad/s or m/s].
        ros: the ROS messages that drive it through rosbridge ("baxter" or "controller").
    """

    name: str
    arm: str
    description: str
    urdf: str
    joints: tuple[str, ...]
    tool: str
    tool_offset: tuple[float, float, float]
    approach: tuple[float, float, float]
    home: tuple[float, ...]
    gripper: tuple[str, ...]
    limits: dict[str, dict[str, float]] = field(default_factory=dict)
    arms: tuple[str, ...] = ()
    ros: str = "controller"


@functools.lru_cache(maxsize=1)
def known_robots() -> tuple[str, ...]:
    """The names of the shipped robot data files, sorted."""
    files = importlib.resources.files(__name__).iterdir()
    return tuple(sorted(f.name[:-5] for f in files if f.name.endswith(".yaml")))


def reach_of(name: str) -> float | None:
    """A known robot's reach [m]: no posture puts its tool farther from the base; None if unknown."""
    if name not in known_robots():
        return None
    reach = _raw(name).get("reach")
    return float(reach) if isinstance(reach, (int, float)) and not isinstance(reach, bool) else None


def trac_ik_of(name: str) -> dict[str, Any] | None:
    """TRAC-IK's published figures for a known robot's arm ({success, mean_ms, arm}), or None."""
    fig = _raw(name).get("trac_ik") if name in known_robots() else None
    return dict(fig) if isinstance(fig, dict) else None


def arms_of(name: str) -> tuple[str, ...]:
    """The arms a known robot has ("left", "right"), or () for a one-armed robot."""
    return tuple(_raw(name).get("arms", ()))


@functools.cache
def _raw(name: str) -> dict[str, Any]:
    if name not in known_robots():
        raise InputError(f"unknown robot {name!r}; known robots: {', '.join(known_robots())}")
    text = importlib.resources.files(__name__).joinpath(f"{name}.yaml").read_text(encoding="utf-8")
    doc = yaml.safe_load(text)
    if not isinstance(doc, dict) or set(doc) - set(FIELDS) or set(REQUIRED) - set(doc):
        raise InputError(f"robot data file {name}.yaml: wants the fields {', '.join(REQUIRED)} "
                         f"(and optionally the others of {', '.join(FIELDS)})")
    return doc


@functools.cache
def robot_data(name: str, arm: str | None = None) -> RobotData:
    """The data of robot `name` for `arm` (a one-armed robot takes None; a two-armed one its first by default).

    Raises:
        InputError: an unknown robot or arm, or a data file that does not hold together.
    """
    doc = _raw(name)
    arms = tuple(doc.get("arms", ()))
    if arms:
        arm = arms[0] if arm is None else arm
        if arm not in arms:
            raise InputError(f"robot {name} has the arms {', '.join(arms)}, not {arm!r}")
    elif arm not in (None, ""):
        raise InputError(f"robot {name} has one arm: give no arm (not {arm!r})")
    side = arm or ""
    joints = tuple(str(j).format(arm=side) for j in doc["joints"])
    home = [float(v) for v in doc["home"]]
    if arms and side != arms[0]:
        home = [h * float(s) for h, s in zip(home, doc["mirror"])]
    limits: dict[str, dict[str, float]] = {}
    for kind, per_joint in (doc.get("limits") or {}).items():
        for j, v in per_joint.items():
            limits.setdefault(str(j).format(arm=side), {})[str(kind)] = float(v)
    data = RobotData(
        name=name, arm=side, description=str(doc["description"]), urdf=str(doc["urdf"]), joints=joints,
        tool=str(doc["tool"]).format(arm=side), tool_offset=_vec3(doc.get("tool_offset", (0, 0, 0))),
        approach=_vec3(doc["approach"]), home=tuple(home),
        gripper=tuple(str(g).format(arm=side, a=side[:1]) for g in doc.get("gripper") or ()), limits=limits, arms=arms,
        ros=str(doc.get("ros", "controller")))
    _check(data, doc)
    return data


def _vec3(v: Any) -> tuple[float, float, float]:
    x, y, z = (float(a) for a in v)
    return (x, y, z)


def _check(data: RobotData, doc: dict[str, Any]) -> None:
    where = f"robot data file {data.name}.yaml"
    if len(data.home) != len(data.joints) or len(set(data.joints)) != len(data.joints):
        raise InputError(f"{where}: home needs one value per joint, and the joints must differ")
    if abs(math.sqrt(sum(a * a for a in data.approach)) - 1.0) > 1e-12:
        raise InputError(f"{where}: approach must be a unit vector")
    if set(doc.get("limits") or {}) - set(LIMIT_KINDS):
        raise InputError(f"{where}: limits are {', '.join(LIMIT_KINDS)}")
    if set(data.limits) - set(data.joints):
        raise InputError(f"{where}: limits name joints that are not in joints")
    if data.ros not in ROS_PROTOCOLS:
        raise InputError(f"{where}: ros is {' or '.join(ROS_PROTOCOLS)}")
    if not all(math.isfinite(v) for v in data.home + data.tool_offset):
        raise InputError(f"{where}: home and tool_offset must be finite")
