# A workbench of thirty supervisor states: seven tools and containers to grasp, and fifteen
# ways to use them (pour, place, wipe, screw, unlock). The viewer's tests draw its machine.
afford: 1
scene: workbench30
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: bottle
    pose: {position: [0.55, 0.45, -0.05]}
    actions: [pour, place]
    slots: [grasp]
  - name: beaker
    pose: {position: [0.82, 0.42, -0.05]}
    actions: [pour, place]
    slots:
      - grasp
      - name: pour
        region: {center: [0, 0, 0.18], size: [0.04, 0.04, 0.06]}
  - name: flask
    pose: {position: [0.82, 0.12, -0.05]}
    actions: [place]
    slots:
      - grasp
      - name: pour
        region: {center: [0, 0, 0.2], size: [0.04, 0.04, 0.06]}
  - name: sponge
    pose: {position: [0.55, -0.18, -0.05]}
    actions: [wipe]
    slots: [grasp]
  - name: brush
    pose: {position: [0.55, -0.45, -0.05]}
    actions: [wipe]
    slots: [grasp]
  - name: screwdriver
    pose: {position: [0.55, 0.15, -0.05]}
    actions: [screw, place]
    slots: [grasp]
  - name: key
    pose: {position: [0.35, -0.02, -0.05]}
    actions: [unlock]
    slots: [grasp]
  - name: tray
    pose: {position: [0.85, -0.22, -0.06]}
    slots:
      - name: wipe
        region: {center: [0, 0, 0.02], size: [0.3, 0.2, 0.03]}
      - name: place
        approach: {point: [0, 0, 0.01], axis: [0, 0, 1], radius: 0.08, depth: 0.25}
  - name: shelf
    pose: {position: [1.0, 0.28, 0.10]}
    slots:
      - name: place
        approach: {point: [0, 0, 0.01], axis: [0, 0, 1], radius: 0.08, depth: 0.25}
  - name: box
    pose: {position: [0.82, -0.52, -0.05]}
    slots:
      - name: screw
        approach: {point: [0, 0, 0.08], axis: [0, 0, 1], radius: 0.03, depth: 0.2}
      - name: unlock
        approach: {point: [0.05, 0, 0.05], axis: [1, 0, 0], radius: 0.03, depth: 0.2}
