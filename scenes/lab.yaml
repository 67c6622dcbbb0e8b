# A bench-top lab in millimetres: pour from a bottle into a beaker, wipe the tray with a
# sponge, put the beaker on the tray. Shows regions (pour, wipe, place) beside funnels.
afford: 1
scene: lab
units: {length: mm, angle: rad}
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: bottle
    pose: {position: [650, 300, -50]}
    actions: [pour]
    slots:
      - name: grasp
        approach: {point: [0, 0, 120], axis: [-1, 0, 0.2], radius: 60, depth: 300}
  - name: beaker
    pose: {position: [720, 100, -50]}
    actions: [place]
    slots:
      - name: grasp
        approach: {point: [0, 0, 60], axis: [0, 0, 1], radius: 50, depth: 300}
      - name: pour
        region: {center: [0, 0, 180], size: [40, 40, 60]}
  - name: sponge
    pose: {position: [600, -200, -50], rpy: [0, 0, 0.5]}
    actions: [wipe]
    slots: [grasp]
  - name: tray
    pose: {position: [780, -120, -55], rpy: [0, 0, -0.3]}
    slots:
      - name: wipe
        region: {center: [0, 0, 20], size: [300, 200, 30]}
      - name: place
        approach: {point: [0, 0, 10], axis: [0, 0, 1], radius: 80, depth: 250}
