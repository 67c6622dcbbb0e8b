# expect: 5:12 must name at least one action
afford: 1
scene: s
robot:
  actions: []
  name: baxter
objects: []
