# The paper's kitchen (scenes/kitchen.yaml) laid out for a Universal Robots UR5 (the UR3 and UR10 take the same file, scaled): the same pot, lid and scoop
# and the same task (grasp the lid, cover the pot), placed where this arm reaches from its home
# posture. Positions are in the robot's base frame [m]; the table top is the base's plane, z = 0.
afford: 1
scene: kitchen_ur5
robot:
  name: ur5
  actions: [grasp]
objects:
  - name: pot
    pose: {position: [0.50, 0.25, 0.00]}
    slots:
      # the lid is lowered onto the pot along its vertical axis
      - name: cover
        approach: {point: [0, 0, 0.12], axis: [0, 0, 1], radius: 0.08, depth: 0.3}
      # the scoop pours inside the pot's opening
      - name: fill
        region: {center: [0, 0, 0.16], size: [0.12, 0.12, 0.08]}
  - name: lid
    pose: {position: [0.45, -0.10, 0.00]}
    actions: [cover]
    slots:
      # grasp the lid's knob from above
      - name: grasp
        approach: {point: [0, 0, 0.04], axis: [0, 0, 1], radius: 0.1, depth: 0.4}
  - name: scoop
    pose: {position: [0.35, 0.40, 0.00]}
    actions: [fill]
    slots:
      - name: grasp
        approach: {point: [0, 0, 0.03], axis: [0, 0, 1], radius: 0.1, depth: 0.4}
