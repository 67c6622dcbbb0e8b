# expect: 5:8 robot panda has one arm: remove robot.arm
afford: 1
scene: s
robot:
  arm: left
  name: panda
  actions: [grasp]
objects: []
