# The paper's kitchen (scenes/kitchen.yaml) laid out for an SO-101 (the SO-100 takes the same), a desk arm with a 0.4 m reach: a smaller kitchen: the same pot, lid and scoop
# and the same task (grasp the lid, cover the pot), placed where this arm reaches from its home
# posture. Positions are in the robot's base frame [m]; the desk is the base's plane, z = 0.
afford: 1
scene: kitchen_so101
robot:
  name: so101
  actions: [grasp]
objects:
  - name: pot
    pose: {position: [0.26, 0.08, 0.00]}
    slots:
      # the lid is lowered onto the pot along its vertical axis
      - name: cover
        approach: {point: [0, 0, 0.06], axis: [0, 0, 1], radius: 0.04, depth: 0.15}
      # the scoop pours inside the pot's opening
      - name: fill
        region: {center: [0, 0, 0.08], size: [0.06, 0.06, 0.04]}
  - name: lid
    pose: {position: [0.22, -0.10, 0.00]}
    actions: [cover]
    slots:
      # grasp the lid's knob from above
      - name: grasp
        approach: {point: [0, 0, 0.02], axis: [0, 0, 1], radius: 0.05, depth: 0.2}
  - name: scoop
    pose: {position: [0.18, 0.17, 0.00]}
    actions: [fill]
    slots:
      - name: grasp
        approach: {point: [0, 0, 0.015], axis: [0, 0, 1], radius: 0.05, depth: 0.2}
