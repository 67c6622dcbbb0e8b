# Universal Robots UR5 (example-robot-data's ur_description, ur5_robot.urdf: no gripper).
description: Universal Robots UR5
urdf: ur_description/urdf/ur5_robot.urdf
joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
tool: tool0
approach: [0, 0, 1]
home: [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]
gripper: []
reach: 1.33
sources:
  reach: "the chain's offsets summed base to tool (afford.ik.reach.reach_bound), rounded up; no posture puts the tool farther from the base"
  tool: the URDF's tool0, the flange (ROS-Industrial's convention)
  approach: tool0's z points out of the flange
  home: the tool pointing down in front of the base, elbow up (UR's usual start posture)
  limits: "the URDF's: +-2pi on every joint but the elbow (+-pi), as the controller allows"
