# expect: 8:11 has the robot's name
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: baxter
