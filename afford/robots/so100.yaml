# The Standard Open SO-100 arm (example-robot-data's so_arm_description): five joints and a jaw.
description: SO-100 arm
urdf: so_arm_description/urdf/so100.urdf
joints: [shoulder_pan, shoulder_lift, elbow_flex, wrist_flex, wrist_roll]
tool: gripper
tool_offset: [-0.01, -0.08, 0.0]
approach: [0, -1, 0]
home: [0.0, 1.75, -1.57, -0.65, 0.0]
gripper: [gripper]
reach: 0.55
sources:
  reach: "the chain's offsets summed base to tool (afford.ik.reach.reach_bound), rounded up; no posture puts the tool farther from the base"
  tool: "no TCP in the URDF: the gripper link, moved between the jaws"
  tool_offset: "Fixed_Jaw.stl reaches y = -0.106 m in the gripper link; the point is 2.6 cm inside the tip, beside the moving jaw's pivot"
  approach: the jaws reach along the gripper link's -y
  home: "mid range of the shoulder and elbow: the jaws reach forward, level, along the base's -y (this URDF's forward)"
  limits: "the URDF's (1 rad/s on every joint)"
