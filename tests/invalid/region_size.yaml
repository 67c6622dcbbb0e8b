# expect: 11:43 every region.size must be greater than 0
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: pot
    slots:
      - name: fill
        region: {center: [0, 0, 0], size: [0.1, 0, 0.1]}
