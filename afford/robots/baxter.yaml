# Rethink Robotics Baxter, one arm of two (example-robot-data's baxter_description).
description: Rethink Baxter (one arm)
urdf: baxter_description/urdf/baxter.urdf
arms: [left, right]
joints: ["{arm}_s0", "{arm}_s1", "{arm}_e0", "{arm}_e1", "{arm}_w0", "{arm}_w1", "{arm}_w2"]
tool: "{arm}_gripper"
approach: [0, 0, 1]
home: [-0.3474, -1.0846, -0.7614, 1.6503, 0.3608, 1.1512, -0.4148]
mirror: [-1, 1, -1, 1, -1, 1, -1]
gripper: ["{a}_gripper_l_finger_joint", "{a}_gripper_r_finger_joint"]
reach: 1.72
trac_ik: {success: 0.9962, mean_ms: 0.43, arm: Baxter}
ros: baxter
sources:
  trac_ik: TRAC-IK v1.4.6 (C++) README's table, full pose at 1e-5 within 5 ms from mid range
  reach: "the chain's offsets summed base to tool (afford.ik.reach.reach_bound), rounded up; no posture puts the tool farther from the base"
  joints: the URDF's seven joints of each arm, shoulder to wrist
  tool: the URDF's <arm>_gripper frame, between the fingers
  approach: the fingers point along the gripper frame's z
  home: "the left arm's minimum of the joint-centring cost with the fingers down at (0.65, 0.2, 0.15) m, solved offline with SLSQP (docs/ik.md); the right arm's is its mirror image"
  limits: the URDF's (the arm joints have none that are placeholders)
  ros: "Rethink's SDK: baxter_core_msgs/JointCommand on /robot/limb/<arm>/joint_command, not ROS's controller topics (baxter_interface)"
