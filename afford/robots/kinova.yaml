# Kinova Jaco2 j2s6s200 (example-robot-data's kinova_description): six joints, three unbounded.
description: Kinova Jaco2 (j2s6s200)
urdf: kinova_description/robots/kinova.urdf
joints: [j2s6s200_joint_1, j2s6s200_joint_2, j2s6s200_joint_3, j2s6s200_joint_4, j2s6s200_joint_5, j2s6s200_joint_6]
tool: j2s6s200_end_effector
approach: [0, 0, 1]
home: [0.0, 2.9, 1.3, -2.07, 1.4, 0.0]
gripper: []
sources:
  tool: the URDF's j2s6s200_end_effector, between the (fixed) fingers
  approach: the end effector's z points out of the hand
  home: "Kinova's home posture (joints 2-5 at 2.9, 1.3, -2.07, 1.4 rad; 4 taken to the same angle mod 2pi)"
  limits: "the URDF's: joints 1, 4 and 6 are continuous (unbounded)"
