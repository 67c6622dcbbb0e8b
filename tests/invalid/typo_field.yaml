# expect: 10:14 did you mean 'slots'
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: lid
    states:
      open: {slotz: [a]}
    initial: open
