# expect: 9:5 merge keys
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - &a {name: lid}
  - <<: *a
    name: pot
