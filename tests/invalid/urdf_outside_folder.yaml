# expect: 5:9 robot.urdf '../arms/my_arm.urdf' must be a path inside the scene's folder
afford: 1
scene: s
robot:
  urdf: ../arms/my_arm.urdf
  tool: tool0
  actions: [grasp]
objects: []
