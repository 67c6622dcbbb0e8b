# expect: 9:5 unknown field 'colour' in object 'lid'
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: lid
    colour: red
