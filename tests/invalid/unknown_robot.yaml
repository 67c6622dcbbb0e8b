# expect: 5:9 unknown robot 'kuka': known robots are baxter, kinova, panda, so100, so101, ur10, ur3, ur5, xarm7, z1; any other arm needs robot.urdf and robot.tool
afford: 1
scene: s
robot:
  name: kuka
  actions: [grasp]
objects: []
