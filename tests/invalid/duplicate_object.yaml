# expect: 9:11 object 'lid' is defined twice (first at 8:11)
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: lid
  - name: lid
