# expect: 8:11 is not a valid name
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: 2lid
