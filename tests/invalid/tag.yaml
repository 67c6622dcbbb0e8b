# expect: 7:10 YAML tag
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects: !!python/object/apply:os.system [echo]
