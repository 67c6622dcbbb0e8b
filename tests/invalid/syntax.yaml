# expect: 9:1 YAML syntax
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: [a
