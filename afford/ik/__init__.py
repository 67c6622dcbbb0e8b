"""Differential inverse kinematics on any serial arm: a CasADi QP per tick (PAPER.md §6, docs/ik.md).

    from afford.ik import ArmIK
    ik = ArmIK(arm="left")              # the default robot's left arm; ArmIK(robot="panda"), ...
    q = ik.step(q, p_target)            # one tick, safe by construction
    result = ik.solve(p_target, R)      # iterated to convergence
"""

from afford.ik.arm import ArmIK, IKStats, IKWeights
from afford.ik.backend import IKBackend
from afford.ik.kinematics import R_DOWN, approach_rotation, centring_cost, centring_gradient
from afford.ik.robot import ArmModel, find_urdf, load_arm, load_urdf_arm
from afford.ik.solve import IKResult, solve_ik

__all__ = [
    "ArmIK", "ArmModel", "IKBackend", "IKResult", "IKStats", "IKWeights", "R_DOWN", "approach_rotation",
    "centring_cost", "centring_gradient", "find_urdf", "load_arm", "load_urdf_arm", "solve_ik",
]
