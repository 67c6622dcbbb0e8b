#!/usr/bin/python3
"""An arm on ROS's usual controller topics played by a rospy node, for the live tests (a Panda
by default; run under Debian's python3 + env.sh).

Like ros_control's controllers: a position controller takes a `std_msgs/Float64MultiArray`
(one value per joint, the chain's order); a trajectory controller a
`trajectory_msgs/JointTrajectory` (joint names in any order, one point). A command with the
wrong count, unknown names or a value outside the joint limits is recorded and not followed.
Each 10 ms the joints move towards the target at most at their speed limits; with no new
command the target stays (the controllers hold their last command). The node publishes
`sensor_msgs/JointState` at 100 Hz with the arm's joints in a shuffled order among the
fingers', and records, flushed as they come, in OUT/: commands.csv (wall, ok, in_limits,
ahead [s, a trajectory point's time from start], c0..) and states.csv (wall, q0..), both in
the chain's order. `--bad-every K` makes every K-th state unusable (a joint missing, then a
NaN, by turns) and counts them in OUT/bad.txt.
"""

import argparse
import math
import random
import threading
import time

import rospy
from ros_node_tools import publish_state, run_at, step_towards
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

PANDA = ("panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4", "panda_joint5", "panda_joint6",
         "panda_joint7")
FINGERS = ("panda_finger_joint1", "panda_finger_joint2")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--names", nargs="+", default=list(PANDA))
    ap.add_argument("--q0", type=float, nargs="+", required=True)
    ap.add_argument("--lower", type=float, nargs="+", required=True)
    ap.add_argument("--upper", type=float, nargs="+", required=True)
    ap.add_argument("--vmax", type=float, nargs="+", required=True)
    ap.add_argument("--kind", choices=("Float64MultiArray", "JointTrajectory"), default="Float64MultiArray")
    ap.add_argument("--state-topic", default="/joint_states")
    ap.add_argument("--command-topic", default="/joint_group_position_controller/command")
    ap.add_argument("--bad-every", type=int, default=0)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    names, n = list(a.names), len(a.names)
    lock = threading.Lock()
    s = {"q": list(a.q0), "target": list(a.q0)}
    files = {k: open(f"{a.out}/{k}.csv", "w", buffering=1)  # noqa: SIM115 -- open for the node's life
             for k in ("commands", "states")}
    files["commands"].write("wall,ok,in_limits,ahead," + ",".join(f"c{i}" for i in range(n)) + "\n")
    files["states"].write("wall," + ",".join(f"q{i}" for i in range(n)) + "\n")

    def take(ok, q, ahead=0.0):
        inside = ok and all(lo <= v <= hi for v, lo, hi in zip(q, a.lower, a.upper))
        row = (list(q) + [0.0] * n)[:n]
        files["commands"].write(f"{time.time():.6f},{int(ok)},{int(inside)},{ahead:.6f},"
                                + ",".join(f"{v:.9f}" for v in row) + "\n")
        if inside:
            with lock:
                s["target"] = list(q)

    def on_position(m):
        take(len(m.data) == n, list(m.data))

    def on_trajectory(m):
        ok = len(m.points) == 1 and sorted(m.joint_names) == sorted(names) and len(m.points[0].positions) == n
        if not ok:
            take(False, [])
            return
        by_name = dict(zip(m.joint_names, m.points[0].positions))
        take(True, [by_name[j] for j in names], m.points[0].time_from_start.to_sec())

    rospy.init_node("fake_panda", disable_signals=False)
    if a.kind == "Float64MultiArray":
        rospy.Subscriber(a.command_topic, Float64MultiArray, on_position, queue_size=10, tcp_nodelay=True)
    else:
        from trajectory_msgs.msg import JointTrajectory

        rospy.Subscriber(a.command_topic, JointTrajectory, on_trajectory, queue_size=10, tcp_nodelay=True)
    pub = rospy.Publisher(a.state_topic, JointState, queue_size=10, tcp_nodelay=True)
    order = names + list(FINGERS)
    random.Random(7).shuffle(order)  # a driver's own order: the arm's joints found by name
    if order[:n] == names:
        order.reverse()
    dt, count = 0.01, {"states": 0, "bad": 0}

    def tick():
        with lock:
            step_towards(s["q"], s["target"], a.vmax, dt)
            q = list(s["q"])
        value, shown = dict(zip(names, q)), list(order)
        count["states"] += 1
        if a.bad_every and count["states"] % a.bad_every == 0:
            count["bad"] += 1
            if count["bad"] % 2:
                shown.remove(names[2])  # a state without one of the arm's joints
            else:
                value[names[0]] = math.nan
            with open(f"{a.out}/bad.txt", "w") as f:
                f.write(str(count["bad"]))
        publish_state(pub, shown, [value.get(j, 0.04) for j in shown], files["states"], q)

    run_at(dt, tick)

if __name__ == "__main__":
    main()
