# expect: 11:26 approach.axis has zero length
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: lid
    slots:
      - name: grasp
        approach: {axis: [0, 0, 0]}
