# UFACTORY xArm7 (example-robot-data's xarm_description).
description: UFACTORY xArm7
urdf: xarm_description/urdf/xarm7.urdf
joints: [joint1, joint2, joint3, joint4, joint5, joint6, joint7]
tool: link_eef
approach: [0, 0, 1]
home: [0.0, 0.0, 0.0, 1.5708, 0.0, 1.5708, 0.0]
gripper: []
reach: 1.09
sources:
  reach: "the chain's offsets summed base to tool (afford.ik.reach.reach_bound), rounded up; no posture puts the tool farther from the base"
  tool: the URDF's link_eef (at joint7's flange)
  approach: link_eef's z points out of the flange
  home: the tool pointing down in front of the base (joints 4 and 6 at pi/2)
  limits: "the URDF's: +-2pi on joints 1, 3, 5 and 7, as the controller allows"
