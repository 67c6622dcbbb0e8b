# expect: 5:8 robot.arm must be one of left, right
afford: 1
scene: s
robot:
  arm: middle
  name: baxter
  actions: [grasp]
objects: []
