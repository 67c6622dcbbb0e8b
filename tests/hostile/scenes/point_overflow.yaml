# expect: 14:34 approach.point[2] must be within ±1e+09 m of the robot base; found 1.7e+308 m
afford: 1
scene: kitchen
robot:
  name: baxter
  arm: left
  actions: [grasp]
objects:
  - name: pot
    pose: {position: [0.80, 0.25, -0.05]}
    slots:
      # the lid is lowered onto the pot along its vertical axis
      - name: cover
        approach: {point: [0, 0, 1.7e308], axis: [0, 0, 1], radius: 0.08, depth: 0.30}
      # the scoop pours inside the pot's opening
      - name: fill
        region: {center: [0, 0, 0.16], size: [0.12, 0.12, 0.08]}
  - name: lid
    pose: {position: [0.70, -0.05, -0.05], rpy: [0, 0, 0]}
    actions: [cover]
    slots:
      # grasp the lid's knob from above
      - name: grasp
        approach: {point: [0, 0, 0.04], axis: [0, 0, 1], radius: 0.10, depth: 0.40}
  - name: scoop
    pose: {position: [0.65, 0.35, -0.05]}
    actions: [fill]
    slots:
      - name: grasp
        approach: {point: [0, 0, 0.03], axis: [0, 0, 1], radius: 0.10, depth: 0.40}
