# expect: 9:29 '30 deg' is an angle
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: lid
    pose: {position: [0, 0, 30 deg]}
