# expect: 11:9 slot 'grasp' is given twice
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: lid
    slots:
      - grasp
      - grasp
