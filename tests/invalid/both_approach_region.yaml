# expect: 12:17 has both 'approach' and 'region'
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: pot
    slots:
      - name: fill
        approach: {}
        region: {center: [0, 0, 0], size: [1, 1, 1]}
