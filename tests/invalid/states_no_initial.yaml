# expect: 9:13 needs 'initial: STATE'
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: lock
    states: {open: {slots: [lock]}}
