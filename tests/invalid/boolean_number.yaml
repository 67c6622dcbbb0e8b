# expect: 11:28 approach.radius must be a number; found 'true'
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: lid
    slots:
      - name: grasp
        approach: {radius: yes}
