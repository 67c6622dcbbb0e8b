# The SO-101 arm (example-robot-data's so_arm_description): five joints and a jaw.
description: SO-101 arm
urdf: so_arm_description/urdf/so101.urdf
joints: [shoulder_pan, shoulder_lift, elbow_flex, wrist_flex, wrist_roll]
tool: gripper_frame_link
approach: [0, 0, 1]
home: [0.0, 0.0, 0.0, 0.0, 0.0]
gripper: [gripper]
limits:
  velocity: {shoulder_pan: 4.7, shoulder_lift: 4.7, elbow_flex: 4.7, wrist_flex: 4.7, wrist_roll: 4.7}
reach: 0.56
sources:
  reach: "the chain's offsets summed base to tool (afford.ik.reach.reach_bound), rounded up; no posture puts the tool farther from the base"
  tool: the URDF's gripper_frame_link, between the jaws
  approach: gripper_frame_link's z points out of the jaws
  home: the middle of every joint's range
  velocity: "the URDF's 10 rad/s is a placeholder; the STS3215 servo's no-load speed is 0.222 s per 60 degrees at 7.4 V (4.7 rad/s)"
