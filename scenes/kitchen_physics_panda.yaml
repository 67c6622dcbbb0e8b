# The Panda's kitchen (kitchen_panda.yaml) made physics-ready as kitchen_physics.yaml is the
# paper's: the same places, each object with kitchen_physics.yaml's shape and mass. The Panda's
# base is the origin, on the table top, which is the ground. Its fingers open to 80 mm: the lid and the scoop are upright
# cylinders it closes on from above; the pot does not move.
afford: 1
scene: kitchen_physics_panda
physics: {ground: 0.0}
robot:
  name: panda
  actions: [grasp]
objects:
  - name: pot
    pose: {position: [0.55, 0.20, 0.0]}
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
    pose: {position: [0.45, -0.15, 0.0]}
    shape: {kind: cylinder, radius: 0.02, height: 0.08, offset: [0, 0, 0.04]}
    mass: 0.15
    actions: [cover]
    slots:
      - name: grasp
        approach: {point: [0, 0, 0.04], axis: [0, 0, 1], radius: 0.10, depth: 0.40}
  - name: scoop
    pose: {position: [0.40, 0.35, 0.0]}
    shape: {kind: cylinder, radius: 0.015, height: 0.08, offset: [0, 0, 0.04]}
    mass: 0.1
    actions: [fill]
    slots:
      - name: grasp
        approach: {point: [0, 0, 0.03], axis: [0, 0, 1], radius: 0.10, depth: 0.40}
