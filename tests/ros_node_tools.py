"""What the rospy robot nodes of the live tests share (ros_fake_baxter, ros_fake_panda; run under
Debian's python3 + env.sh): the joints' follower, the joint-state publication and the 100 Hz tick."""

import time

import rospy
from sensor_msgs.msg import JointState


def step_towards(q, target, speeds, dt):
    """Each joint of `q` (in place) towards its target by at most speed x dt."""
    for i, speed in enumerate(speeds):
        step = speed * dt
        q[i] += max(-step, min(step, target[i] - q[i]))


def publish_state(pub, names, positions, record, q):
    """One JointState of `names` at `positions`, and the arm's `q` recorded (wall, q0..) in `record`."""
    msg = JointState(name=list(names), position=list(positions), velocity=[], effort=[])
    msg.header.stamp = rospy.Time.now()
    pub.publish(msg)
    record.write(f"{time.time():.6f}," + ",".join(f"{v:.9f}" for v in q) + "\n")


def run_at(dt, tick):
    """`tick()` every `dt` [s] on absolute deadlines until the node shuts down."""
    nxt = time.monotonic()
    while not rospy.is_shutdown():
        tick()
        nxt += dt
        time.sleep(max(0.0, nxt - time.monotonic()))
