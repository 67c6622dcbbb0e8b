# Kinova Jaco2 j2s6s200 (example-robot-data's kinova_description): six joints, three unbounded.
description: Kinova Jaco2 (j2s6s200)
urdf: kinova_description/robots/kinova.urdf
joints: [j2s6s200_joint_1, j2s6s200_joint_2, j2s6s200_joint_3, j2s6s200_joint_4, j2s6s200_joint_5, j2s6s200_joint_6]
tool: j2s6s200_end_effector
approach: [0, 0, 1]
home: [0.5051, 4.0978, 1.7777, -1.2188, 5.0671, -0.7577]
gripper: []
reach: 1.27
trac_ik: {success: 0.9978, mean_ms: 0.41, arm: Jaco2}
sources:
  trac_ik: TRAC-IK v1.4.6 (C++) README's table, full pose at 1e-5 within 5 ms from mid range
  reach: "the chain's offsets summed base to tool (afford.ik.reach.reach_bound), rounded up; no posture puts the tool farther from the base"
  tool: the URDF's j2s6s200_end_effector, between the (fixed) fingers
  approach: the end effector's z points out of the hand
  home: "the hand pointing down at (0, -0.5, 0.3) m: afford's tick iterated from mid range with the joint-centring term (13 % of each range from the nearest limit)"
  limits: "the URDF's: joints 1, 4 and 6 are continuous (unbounded)"
