# expect: 2:1 missing the required field 'scene'
afford: 1
robot: {name: baxter, actions: [grasp]}
objects: []
