# expect: 9:29 must be a finite number
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: lid
    pose: {position: [0, 0, .nan]}
