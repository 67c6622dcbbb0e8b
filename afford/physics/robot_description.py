"""What the world builder needs to know of an arm: its URDF, arm joints, tool frame, fingers.

Plain data, so that a robot data file can supply it; `baxter(arm)` gives Baxter's.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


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


def baxter(arm: str = "left") -> RobotDescription:
    """Baxter's `arm` with its electric gripper, from example-robot-data's URDF."""
    from afford.ik.robot import JOINTS, find_urdf

    urdf = find_urdf()
    side = arm[0]
    # robots/baxter_description/urdf/baxter.urdf -> the share folder holding example-robot-data
    share = urdf.parents[4]
    stroke = 0.020833  # the URDF's finger limit: left finger 0..+stroke, right -stroke..0
    return RobotDescription(
        urdf=urdf,
        arm_joints=tuple(f"{arm}_{j}" for j in JOINTS),
        tool_frame=f"{arm}_gripper",
        fingers=((f"{side}_gripper_l_finger_joint", stroke, 0.0),
                 (f"{side}_gripper_r_finger_joint", -stroke, 0.0)),
        package_root=share,
        kp=(3000.0, 3000.0, 2000.0, 2000.0, 800.0, 800.0, 500.0),
    )
