# Unitree Z1 (example-robot-data's z1_description): six joints and a one-jaw gripper.
description: Unitree Z1
urdf: z1_description/urdf/z1.urdf
joints: [joint1, joint2, joint3, joint4, joint5, joint6]
tool: gripperStator
tool_offset: [0.12, 0.0, 0.0]
approach: [1, 0, 0]
home: [0.0, 1.5, -1.0, -0.5, 0.0, 0.0]
gripper: [jointGripper]
reach: 0.97
sources:
  reach: "the chain's offsets summed base to tool (afford.ik.reach.reach_bound), rounded up; no posture puts the tool farther from the base"
  tool: "no tool frame in the URDF: the gripperStator body, at the wrist, moved along x between the jaws"
  tool_offset: "z1_GripperStator.STL reaches x = 0.149 m; the point is 3 cm inside the jaws' tips"
  approach: the jaws reach along gripperStator's x (joint6 turns about it)
  home: "the jaws pointing forward, level, at (0.48, 0, 0.40) m (pointing down in front of the base puts joint4 on its limit)"
  limits: the URDF's
