# A drawer under a bench: pull it open, put the cup in, push it shut.
# The drawer is stateful; pull and push are contact actions (the robot touches the handle,
# it never carries the drawer): ACTION(drawer.closed) ends when the gripper has stayed at
# the handle for the dwell time, and the drawer is then open (`becomes: open`).
afford: 1
scene: drawer
units: {length: cm, angle: deg}
robot:
  name: baxter
  actions: [grasp, pull, push]
  contact: [pull, push]
objects:
  - name: drawer
    pose: {position: [75, 0, -15]}
    initial: closed
    states:
      closed:
        slots:
          - name: pull                  # the handle, reached from above
            approach: {point: [-12, 0, 2], axis: [0, 0, 1], radius: 5, depth: 30}
            becomes: open
      open:
        slots:
          - name: push                  # the drawer front, 20 cm nearer once pulled out
            approach: {point: [-32, 0, 0], axis: [-1, 0, 0], radius: 6, depth: 30}
            becomes: closed
          - name: put_in                # the inside of the open drawer
            region: {center: [-20, 0, 8], size: [16, 24, 10]}
  - name: cup
    pose: {position: [65, 30, -5]}
    actions: [put_in]
    slots:
      - name: grasp
        approach: {point: [0, 0, 3], axis: [0, 0, 1], radius: 8, depth: 35}
