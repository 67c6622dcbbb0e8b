# expect: 11:27 approach.depth must be greater than 0
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: lid
    slots:
      - name: grasp
        approach: {depth: 0}
