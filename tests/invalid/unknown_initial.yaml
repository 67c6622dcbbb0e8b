# expect: 9:14 initial state 'shut' is not one of its states
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: lock
    initial: shut
    states: {open: {slots: [lock]}, closed: {slots: [unlock]}}
