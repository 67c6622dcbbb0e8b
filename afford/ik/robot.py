"""The Baxter arm model: the `example-robot-data` URDF, reduced to one arm's seven joints."""

from __future__ import annotations

import functools
import importlib.metadata
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from afford.errors import IKError, InputError

ARMS = ("left", "right")
JOINTS = ("s0", "s1", "e0", "e1", "w0", "w1", "w2")
URDF_SUFFIX = "robots/baxter_description/urdf/baxter.urdf"


@dataclass(frozen=True)
class ArmModel:
    """One arm's reduced pinocchio model and its limits.

    Attributes:
        arm: "left" or "right".
        model: the reduced pinocchio model (7 revolute joints; all other joints locked at 0).
        frame_id: the id of the `<arm>_gripper` frame in `model`.
        joint_names: the 7 joint names, base to wrist.
        lower: position limits [rad], shape (7,).
        upper: position limits [rad], shape (7,).
        vmax: velocity limits [rad/s], shape (7,).
    """

    arm: str
    model: pin.Model
    frame_id: int
    joint_names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    vmax: np.ndarray


def find_urdf() -> Path:
    """The Baxter URDF shipped by `example-robot-data` (through its cmeel prefix).

    Raises:
        IKError: the package is missing or no longer ships the file.
    """
    try:
        files = importlib.metadata.files("example-robot-data") or []
    except importlib.metadata.PackageNotFoundError as exc:
        raise IKError("example-robot-data is not installed: it provides the Baxter URDF") from exc
    for f in files:
        if str(f).replace("\\", "/").endswith(URDF_SUFFIX):
            path = Path(f.locate())
            if path.is_file():
                return path
    raise IKError(f"example-robot-data ships no {URDF_SUFFIX}")


@functools.lru_cache(maxsize=1)
def _full_model() -> pin.Model:
    # Kinematics only: no meshes, so no package:// resolution is needed.
    return pin.buildModelFromUrdf(str(find_urdf()))


@functools.lru_cache(maxsize=2)
def load_arm(arm: str = "left") -> ArmModel:
    """Load Baxter and reduce it to `arm`'s seven joints (head, grippers, other arm locked at 0).

    Args:
        arm: "left" or "right".

    Raises:
        InputError: `arm` is neither.
    """
    if arm not in ARMS:
        raise InputError(f"arm must be 'left' or 'right', not {arm!r}")
    full = _full_model()
    names = tuple(f"{arm}_{j}" for j in JOINTS)
    lock = [full.getJointId(n) for n in full.names[1:] if n not in names]
    model = pin.buildReducedModel(full, lock, pin.neutral(full))
    if tuple(model.names[1:]) != names:
        raise IKError(f"unexpected joints after reduction: {list(model.names[1:])}")
    frame = f"{arm}_gripper"
    if not model.existFrame(frame):
        raise IKError(f"the URDF has no frame {frame}")
    return ArmModel(
        arm=arm,
        model=model,
        frame_id=model.getFrameId(frame),
        joint_names=names,
        lower=np.array(model.lowerPositionLimit, dtype=float),
        upper=np.array(model.upperPositionLimit, dtype=float),
        vmax=np.array(model.velocityLimit, dtype=float),
    )
