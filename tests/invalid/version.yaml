# expect: 2:9 format version and must be 1
afford: 2
scene: s
robot: {name: baxter, actions: [grasp]}
objects: []
