"""An upper bound of how far an arm's tool can be from its base: the chain's offsets summed."""

from __future__ import annotations

import numpy as np

from afford.ik.robot import ArmModel


def reach_bound(arm: ArmModel) -> float:
    """The sum of the joint offsets base to tool, the tool's own and any prismatic travel [m].

    By the triangle inequality no posture puts the tool farther than this from the base frame.
    """
    m = arm.model
    frame = m.frames[arm.frame_id]
    total = float(np.linalg.norm(frame.placement.translation))
    j = frame.parentJoint
    while j > 0:
        total += float(np.linalg.norm(m.jointPlacements[j].translation))
        if m.joints[j].shortname().startswith("JointModelP"):  # a slide adds its travel
            q = m.joints[j].idx_q
            total += max(abs(m.lowerPositionLimit[q]), abs(m.upperPositionLimit[q]))
        j = m.parents[j]
    return total
