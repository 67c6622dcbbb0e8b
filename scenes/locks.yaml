# A key and a padlock on a door, written in centimetres and degrees.
# The padlock is stateful: closed it can be unlocked, open it can be locked
# (paper III-A: "a lock can be openable if it is closed and closable if it is open").
afford: 1
scene: locks
units: {length: cm, angle: deg}
robot:
  name: baxter
  arm: right
  actions: [grasp]
objects:
  - name: key
    pose: {position: [62, -28, -3], rpy: [0, 0, 90]}     # lying on the table, turned 90 deg
    actions: [unlock, lock]
    slots:
      - name: grasp
        approach: {point: [0, 0, 1], axis: [0, 0, 1], radius: 6, depth: 30}
  - name: padlock
    # hanging on the door, its keyhole facing the robot (rotated -90 deg about y)
    pose: {position: [85, -10, 20], quaternion: [0, -0.7071068, 0, 0.7071068]}
    initial: closed
    states:
      closed:
        slots:
          - name: unlock
            approach: {point: [0, 0, 0], axis: [0, 0, 1], radius: 3, depth: 20}
            becomes: open
      open:
        slots:
          - name: lock
            approach: {point: [0, 0, 0], axis: [0, 0, 1], radius: 3, depth: 20}
            becomes: closed
          - grasp
