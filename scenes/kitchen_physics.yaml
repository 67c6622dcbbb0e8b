# The paper's kitchen (kitchen.yaml) made physics-ready for `afford simulate --physics`: each
# object has a shape and a mass, and the table top is the ground. The grasp points are the
# kitchen's, so its recordings replay here. The lid and the scoop are handles Baxter's
# electric gripper can close on (its fingers open from 16 to 58 mm): upright cylinders,
# grasped from above; the pot does not move.
afford: 1
scene: kitchen_physics
physics: {ground: -0.05}
robot:
  name: baxter
  arm: left
  actions: [grasp]
objects:
  - name: pot
    pose: {position: [0.80, 0.25, -0.05]}
    shape: {kind: cylinder, radius: 0.08, height: 0.12, offset: [0, 0, 0.06]}
    fixed: true
    slots:
      # the lid is lowered onto the pot along its vertical axis
      - name: cover
        approach: {point: [0, 0, 0.12], axis: [0, 0, 1], radius: 0.08, depth: 0.30}
      # the scoop pours inside the pot's opening
      - name: fill
        region: {center: [0, 0, 0.16], size: [0.12, 0.12, 0.08]}
  - name: lid
    pose: {position: [0.70, -0.05, -0.05]}
    shape: {kind: cylinder, radius: 0.02, height: 0.08, offset: [0, 0, 0.04]}
    mass: 0.15
    actions: [cover]
    slots:
      - name: grasp
        approach: {point: [0, 0, 0.04], axis: [0, 0, 1], radius: 0.10, depth: 0.40}
  - name: scoop
    pose: {position: [0.65, 0.35, -0.05]}
    shape: {kind: cylinder, radius: 0.015, height: 0.08, offset: [0, 0, 0.04]}
    mass: 0.1
    actions: [fill]
    slots:
      - name: grasp
        approach: {point: [0, 0, 0.03], axis: [0, 0, 1], radius: 0.10, depth: 0.40}
