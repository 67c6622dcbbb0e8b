# expect: 9:22 must be a list of 3 numbers
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: lid
    pose: {position: hello}
