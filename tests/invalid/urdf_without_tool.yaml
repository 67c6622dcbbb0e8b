# expect: 5:9 robot.urdf needs robot.tool
afford: 1
scene: s
robot:
  urdf: arms/my_arm.urdf
  actions: [grasp]
objects: []
