"""Forward kinematics, the gripper Jacobian and the joint-centring objective (PAPER.md §6, eq. 13)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from afford.ik.robot import ArmModel
from afford.ik.tolerances import HINT_PARALLEL

# Nominal gripper orientation in free motion: fingers (z) down, x backward, y to the left
# (the yaw a mid-range wrist gives; x forward would put w2 near its limit).
# It is its own mirror image in the base's xz-plane, so it serves both arms.
R_DOWN = np.diag([-1.0, 1.0, -1.0])


class Kinematics:
    """Numerical FK and Jacobian of the tool frame on one arm's reduced model.

    Not thread-safe: it owns one pinocchio Data.
    """

    def __init__(self, arm: ArmModel):
        self.arm = arm
        self.model = arm.model
        self.data = arm.model.createData()
        self.fid = arm.frame_id
        self._at: bytes | None = None  # the q (its bytes) of the kept fk_jacobian answer
        self._kept: tuple[np.ndarray, np.ndarray, np.ndarray] = (np.zeros(3), np.eye(3), np.zeros((6, self.model.nv)))
        self.configuration = arm.configuration  # joint values -> pinocchio's (cos, sin for continuous)

    def fk(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The tool pose in the base frame: position [m] (3,) and rotation (3, 3), copies."""
        pin.forwardKinematics(self.model, self.data, self.configuration(q))
        m = pin.updateFramePlacement(self.model, self.data, self.fid)
        return m.translation.copy(), m.rotation.copy()

    def fk_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Pose and Jacobian: p [m] (3,), R (3, 3), J (6, n) [m/rad; rad/rad].

        J maps dq to the tool's linear velocity (rows 0-2) and angular velocity (rows 3-5),
        both in base-frame axes (LOCAL_WORLD_ALIGNED), so p(q + dq) ≈ p + J[:3] dq.

        The last answer is kept and given again for the same q, bit for bit: a control tick's
        pose of its command is the next tick's linearisation point, computed once. The
        arrays are shared with that cache: read them, never write to them.
        """
        q = np.asarray(q, dtype=float)
        at = q.tobytes()
        if at != self._at:
            J = pin.computeFrameJacobian(self.model, self.data, self.configuration(q), self.fid, pin.LOCAL_WORLD_ALIGNED)
            m = pin.updateFramePlacement(self.model, self.data, self.fid)
            self._kept, self._at = (m.translation.copy(), m.rotation.copy(), J), at
        return self._kept


def rotation_error(R_target: np.ndarray, R: np.ndarray) -> np.ndarray:
    """The rotation [rad] (3,), in base axes, that takes R to R_target: log(R_target Rᵀ)."""
    log: np.ndarray = pin.log3(R_target @ R.T)
    return log


def centring_gradient(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """∇H of eq. 13, H = ½ Σ ((q_i - mid_i)/(upper_i - lower_i))² [1/rad]."""
    span = upper - lower
    grad: np.ndarray = (q - 0.5 * (upper + lower)) / (span * span)
    return grad


def centring_cost(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> float:
    """H(q) of eq. 13 (dimensionless)."""
    return float(0.5 * np.sum(((q - 0.5 * (upper + lower)) / (upper - lower)) ** 2))


def approach_rotation(axis: np.ndarray, x_hint: np.ndarray = R_DOWN[:, 0]) -> np.ndarray:
    """A gripper rotation whose fingers (z) point along -axis, into the object.

    Args:
        axis: the approach axis (3,), pointing out of the object towards the gripper; any length > 0.
        x_hint: the direction the gripper's x should stay closest to (default: the nominal x).

    Returns:
        R (3, 3) with R[:, 2] = -axis/|axis|.
    """
    z = -np.asarray(axis, dtype=float)
    z = z / np.linalg.norm(z)
    x = x_hint - z * (z @ x_hint)
    if np.linalg.norm(x) < HINT_PARALLEL:  # hint parallel to the axis: any perpendicular will do
        x = np.cross(z, [0.0, 1.0, 0.0] if abs(z[1]) < 0.9 else [1.0, 0.0, 0.0])
    x = x / np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])
