# expect: 9:61 both 'rpy' and 'quaternion'
afford: 1
scene: s
robot:
  name: baxter
  actions: [grasp]
objects:
  - name: lid
    pose: {rpy: [0, 0, 0], position: [0, 0, 0], quaternion: [0, 0, 0, 1]}
