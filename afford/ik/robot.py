"""An arm's model: a URDF (example-robot-data's, or a scene's) reduced to the arm's joints.

The robots afford knows by name are described by afford/robots/*.yaml; any other serial arm
comes as a URDF, a tool frame and optionally its joints. Limit hygiene (docs/ik.md): a
continuous joint is an unbounded angle (lower -inf, upper +inf); every other joint needs finite
limits with lower < upper and a positive speed limit, from the URDF or the data file's overrides.
"""

from __future__ import annotations

import functools
import importlib.metadata
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
import pinocchio as pin

from afford.errors import IKError, InputError
from afford.ik.chain import joint_motions
from afford.robots import DEFAULT_ROBOT, MAX_ARM_JOINTS, RobotData, arms_of, known_robots, robot_data

ARMS = ("left", "right")  # Baxter's
JOINTS = ("s0", "s1", "e0", "e1", "w0", "w1", "w2")  # Baxter's, after the arm's prefix
URDF_SUFFIX = "robots/baxter_description/urdf/baxter.urdf"
ROBOTS_DIR = "share/example-robot-data/robots/"
TOOL_FRAME = "afford_tool"  # the frame added at a tool offset
MAX_URDF_BYTES = 8 << 20  # a scene's URDF is read up to this size
_FRAME_PREFERENCE = (pin.FrameType.BODY, pin.FrameType.OP_FRAME, pin.FrameType.FIXED_JOINT, pin.FrameType.JOINT)


@dataclass(frozen=True)
class ArmModel:
    """One arm's reduced pinocchio model and its limits.

    Attributes:
        name: the robot's name (afford/robots/: "panda", "ur5", ...) or its URDF's path.
        arm: "left" or "right" on a two-armed robot, else "".
        model: the reduced pinocchio model (the arm's joints; all others locked at their neutral).
        frame_id: the id of the tool frame in `model`.
        joint_names: the arm's joint names, base to tool.
        lower, upper: position limits [rad or m], shape (n,); a continuous joint's are -inf, +inf.
        vmax: velocity limits [rad/s or m/s], shape (n,).
        continuous: which joints are unbounded angles, shape (n,).
        approach: the unit tool axis (tool frame) that points into the object, shape (3,).
        home: the start posture, shape (n,).
        gripper: the gripper's joint names (not driven by the IK).
    """

    name: str
    arm: str
    model: pin.Model
    frame_id: int
    joint_names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    vmax: np.ndarray
    continuous: np.ndarray
    approach: np.ndarray
    home: np.ndarray
    gripper: tuple[str, ...] = ()

    @property
    def n(self) -> int:
        """The number of arm joints."""
        return len(self.joint_names)

    @property
    def tool_frame(self) -> str:
        return str(self.model.frames[self.frame_id].name)

    def configuration(self, q: np.ndarray) -> np.ndarray:
        """pinocchio's configuration of joint values q (n,): (cos, sin) for a continuous joint."""
        if not self.continuous.any():
            return q
        parts: list[float] = []
        for qi, unbounded in zip(q, self.continuous):
            parts.extend((math.cos(qi), math.sin(qi)) if unbounded else (qi,))
        return np.array(parts)

    def sample_range(self) -> tuple[np.ndarray, np.ndarray]:
        """Where random postures are drawn: the limits, and [-pi, pi] for a continuous joint."""
        lo = np.where(self.continuous, -math.pi, self.lower)
        hi = np.where(self.continuous, math.pi, self.upper)
        return lo, hi

    def mid_range(self) -> np.ndarray:
        """The middle of each joint's range (0 for a continuous joint)."""
        lo, hi = self.sample_range()
        mid: np.ndarray = 0.5 * (lo + hi)
        return mid


def example_robot_data_file(relative: str) -> Path:
    """A file shipped by `example-robot-data` (through its cmeel prefix), by its path under robots/.

    Raises:
        IKError: the package is missing or no longer ships the file.
    """
    try:
        files = importlib.metadata.files("example-robot-data") or []
    except importlib.metadata.PackageNotFoundError as exc:
        raise IKError("example-robot-data is not installed: it provides the robots' URDFs") from exc
    suffix = ROBOTS_DIR + relative
    for f in files:
        if str(f).replace("\\", "/").endswith(suffix):
            path = Path(f.locate())
            if path.is_file():
                return path
    raise IKError(f"example-robot-data ships no robots/{relative}")


def urdf_file(arm: ArmModel) -> Path:
    """The URDF file an arm's model was read from (example-robot-data's, or a scene's)."""
    if arm.name in known_robots():
        return example_robot_data_file(robot_data(arm.name, arm.arm or None).urdf)
    return Path(arm.name)


def find_urdf() -> Path:
    """The Baxter URDF shipped by `example-robot-data`."""
    return example_robot_data_file(URDF_SUFFIX.removeprefix("robots/"))


@functools.lru_cache(maxsize=16)
def _full_model(urdf: str = URDF_SUFFIX.removeprefix("robots/")) -> pin.Model:
    # Kinematics only: no meshes, so no package:// resolution is needed.
    return pin.buildModelFromUrdf(str(example_robot_data_file(urdf)))


@functools.lru_cache(maxsize=32)
def load_arm(arm: str | None = "left", robot: str = DEFAULT_ROBOT) -> ArmModel:
    """Load a known robot (afford/robots/<robot>.yaml) reduced to one arm's joints.

    Args:
        arm: "left" or "right" on a two-armed robot; ignored on a one-armed one (the
            scene refuses an arm there).
        robot: a known robot's name.

    Raises:
        InputError: an unknown robot or arm.
        IKError: the URDF does not hold what the data file says.
    """
    arms = arms_of(robot)
    if arms and arm not in arms:
        raise InputError(f"arm must be {' or '.join(repr(a) for a in arms)}, not {arm!r}")
    data = robot_data(robot, arm if arms else None)
    return reduce_model(_full_model(data.urdf), data)


def load_urdf_arm(path: str | Path, tool: str, joints: Sequence[str] | None = None,
                  tool_offset: Sequence[float] = (0.0, 0.0, 0.0),
                  approach: Sequence[float] = (0.0, 0.0, 1.0)) -> ArmModel:
    """Load any serial arm from its URDF: the joints (default: every joint between the base and `tool`).

    Raises:
        InputError: the file cannot be read or parsed, or names no such tool frame or joints.
        IKError: a joint the chain does not handle, or limits that are missing.
    """
    from afford.untrusted import read_bounded

    try:
        text = read_bounded(path, MAX_URDF_BYTES).decode("utf-8")  # DataError (an InputError) when unreadable
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: the URDF is not UTF-8 text") from exc
    try:
        full = pin.buildModelFromXML(text)
    except (RuntimeError, ValueError) as exc:
        raise InputError(f"{path}: not a URDF pinocchio can read: {exc}") from exc
    if joints is None:
        joints = _chain_joints(full, _frame_id(full, tool, str(path)))
    data = RobotData(name=str(path), arm="", description=str(path), urdf=str(path), joints=tuple(joints),
                     tool=tool, tool_offset=_vec3(tool_offset), approach=_vec3(approach), home=(),
                     gripper=())
    return reduce_model(full, data)


def _vec3(v: Sequence[float]) -> tuple[float, float, float]:
    x, y, z = (float(a) for a in v)
    return (x, y, z)


def _frame_id(model: pin.Model, name: str, where: str) -> int:
    ids = [i for i, f in enumerate(model.frames) if f.name == name]
    if not ids:
        raise InputError(f"{where}: no frame {name!r} (a link or joint name of the URDF)")
    rank = {t: k for k, t in enumerate(_FRAME_PREFERENCE)}
    return min(ids, key=lambda i: rank.get(model.frames[i].type, len(rank)))


def _chain_joints(model: pin.Model, frame_id: int) -> tuple[str, ...]:
    """The moving joints between the root and a frame, base first."""
    chain, j = [], model.frames[frame_id].parentJoint
    while j > 0:
        chain.append(model.names[j])
        j = model.parents[j]
    return tuple(reversed(chain))


def _unclashed(full: pin.Model, lock: list[int]) -> pin.Model:
    """`full`, or a copy whose locked joints no longer share a name with another frame.

    A locked joint becomes a fixed frame of its name, which pinocchio refuses when a link
    has that name too (SO-100's `gripper`): such a joint is renamed `<name>#joint` first.
    """
    counts: dict[str, int] = {}
    for f in full.frames:
        counts[f.name] = counts.get(f.name, 0) + 1
    clashes = [j for j in lock if counts.get(full.names[j], 0) > 1]
    if not clashes:
        return full
    model = pin.Model(full)
    for j in clashes:
        name = model.names[j]
        model.names[j] = f"{name}#joint"
        for i, f in enumerate(model.frames):
            if f.name == name and f.type == pin.FrameType.JOINT:
                f.name = model.names[j]
                model.frames[i] = f
    return model


def reduce_model(full: pin.Model, data: RobotData) -> ArmModel:
    """Reduce `full` to `data`'s joints, add the tool offset, and settle the limits."""
    where = f"robot {data.name}"
    if not 0 < len(data.joints) <= MAX_ARM_JOINTS:
        raise InputError(f"{where}: an arm has 1 to {MAX_ARM_JOINTS} joints before its tool, not {len(data.joints)}")
    missing = [j for j in data.joints if not full.existJointName(j)]
    if missing:
        raise InputError(f"{where}: the URDF has no joint {missing[0]!r}; its joints: {', '.join(full.names[1:])}")
    lock = [full.getJointId(n) for n in full.names[1:] if n not in data.joints]
    model = pin.buildReducedModel(_unclashed(full, lock), lock, pin.neutral(full))
    names = tuple(model.names[1:])
    if names != data.joints:
        raise IKError(f"{where}: the joints must be listed base to tool ({', '.join(names)}), not {', '.join(data.joints)}")
    frame_id = _frame_id(model, data.tool, where)
    if set(_chain_joints(model, frame_id)) != set(names):
        raise InputError(f"{where}: every joint must move the tool frame {data.tool!r} "
                         f"(the joints before it: {', '.join(_chain_joints(model, frame_id)) or 'none'})")
    if any(data.tool_offset):
        f = model.frames[frame_id]
        placement = f.placement * pin.SE3(np.eye(3), np.array(data.tool_offset))
        frame_id = model.addFrame(pin.Frame(TOOL_FRAME, f.parentJoint, frame_id, placement, pin.FrameType.OP_FRAME))
    motions = joint_motions(model)  # raises on a joint the chain does not handle
    continuous = np.array([m.unbounded for m in motions])
    lower, upper, vmax = _limits(model, data, continuous, where)
    bounded_lo, bounded_hi = np.where(continuous, 0.0, lower), np.where(continuous, 0.0, upper)
    home = np.array(data.home, dtype=float) if data.home else 0.5 * (bounded_lo + bounded_hi)
    if np.any(home < lower) or np.any(home > upper):
        raise IKError(f"{where}: the home posture is outside the joint limits")
    approach = np.array(data.approach, dtype=float)
    return ArmModel(name=data.name, arm=data.arm, model=model, frame_id=frame_id, joint_names=names,
                    lower=lower, upper=upper, vmax=vmax, continuous=continuous,
                    approach=approach / np.linalg.norm(approach), home=home, gripper=data.gripper)


def _limits(model: pin.Model, data: RobotData, continuous: np.ndarray,
            where: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    n = len(data.joints)
    lower, upper, vmax = np.empty(n), np.empty(n), np.empty(n)
    for k, name in enumerate(data.joints):
        joint = model.joints[k + 1]
        over = data.limits.get(name, {})
        vmax[k] = over.get("velocity", float(model.velocityLimit[joint.idx_v]))
        if continuous[k]:
            lower[k], upper[k] = -math.inf, math.inf
        else:
            lower[k] = over.get("lower", float(model.lowerPositionLimit[joint.idx_q]))
            upper[k] = over.get("upper", float(model.upperPositionLimit[joint.idx_q]))
            if not (math.isfinite(lower[k]) and math.isfinite(upper[k]) and lower[k] < upper[k]):
                raise IKError(f"{where}: joint {name} needs finite position limits with lower < upper, "
                              f"has [{lower[k]}, {upper[k]}]")
        if not (math.isfinite(vmax[k]) and vmax[k] > 0):
            raise IKError(f"{where}: joint {name} needs a positive speed limit, has {vmax[k]}")
    return lower, upper, vmax
