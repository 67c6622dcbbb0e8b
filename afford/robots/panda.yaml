# Franka Emika Panda (example-robot-data's panda_description).
description: Franka Emika Panda
urdf: panda_description/urdf/panda.urdf
joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
tool: panda_hand_tcp
approach: [0, 0, 1]
home: [0.0, -0.7854, 0.0, -2.3562, 0.0, 1.5708, 0.7854]
gripper: [panda_finger_joint1, panda_finger_joint2]
reach: 1.43
trac_ik: {success: 0.997, mean_ms: 0.38, arm: Panda}
sources:
  trac_ik: TRAC-IK v1.4.6 (C++) README's table, full pose at 1e-5 within 5 ms from mid range
  reach: "the chain's offsets summed base to tool (afford.ik.reach.reach_bound), rounded up; no posture puts the tool farther from the base"
  tool: panda.srdf names panda_hand_tcp the end effector
  approach: the fingers close across the hand's y and point along its z
  home: "franka_ros's ready pose (0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4)"
  limits: the URDF's (Franka's datasheet figures)
