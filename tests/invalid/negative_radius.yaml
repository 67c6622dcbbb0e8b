# expect: 11:28 approach.radius must be greater than 0
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: lid
    slots:
      - name: grasp
        approach: {radius: -0.1}
