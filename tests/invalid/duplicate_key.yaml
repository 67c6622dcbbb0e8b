# expect: 4:1 field 'scene' of the scene is given twice (first at 3:1)
afford: 1
scene: s
scene: t
robot: {name: baxter, actions: [grasp]}
objects: []
