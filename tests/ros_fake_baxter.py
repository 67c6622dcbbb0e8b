#!/usr/bin/python3
"""One Baxter arm played by a rospy node, for the live tests (run under Debian's python3 + env.sh).

Like Baxter's joint position mode: a JointCommand (mode 1, the arm's seven names) sets the
target; each 10 ms the joints move towards it at most speed_ratio x the joint speed limits;
when no command came for the command timeout, the target becomes the current position (the
arm holds). Commands are followed only once /robot/set_super_enable said True. The node
publishes /robot/joint_states at 100 Hz (both arms, as Baxter does) and records, flushed as
they come, in OUT/: commands.csv (wall, mode, names ok, c0..c6), states.csv (wall, q0..q6)
and settings.csv (wall, topic, value) for enable, speed ratio, timeout and the gripper.
"""

import argparse
import threading
import time

import rospy
from baxter_core_msgs.msg import EndEffectorCommand, JointCommand
from ros_node_tools import publish_state, run_at, step_towards
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Float64

JOINTS = ("s0", "s1", "e0", "e1", "w0", "w1", "w2")
VMAX = (2.0, 2.0, 2.0, 2.0, 4.0, 4.0, 4.0)  # [rad/s] Baxter's joint speed limits (URDF)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--arm", default="left")
    ap.add_argument("--q0", type=float, nargs=7, required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    names = [f"{a.arm}_{j}" for j in JOINTS]
    other = [f"{'right' if a.arm == 'left' else 'left'}_{j}" for j in JOINTS]
    lock = threading.Lock()
    s = {"q": list(a.q0), "target": list(a.q0), "last": None, "ratio": 0.3, "timeout": 0.2, "enabled": False}
    files = {k: open(f"{a.out}/{k}.csv", "w", buffering=1)  # noqa: SIM115 -- open for the node's life
             for k in ("commands", "states", "settings")}
    files["commands"].write("wall,mode,names_ok," + ",".join(f"c{i}" for i in range(7)) + "\n")
    files["states"].write("wall," + ",".join(f"q{i}" for i in range(7)) + "\n")
    files["settings"].write("wall,topic,value\n")

    def setting(topic, value):
        files["settings"].write(f"{time.time():.6f},{topic},{value}\n")

    def on_command(m):
        ok = list(m.names) == names and len(m.command) == 7
        files["commands"].write(f"{time.time():.6f},{m.mode},{int(ok)},"
                                + ",".join(f"{v:.9f}" for v in (list(m.command) + [0.0] * 7)[:7]) + "\n")
        if ok and m.mode == 1:
            with lock:
                if s["enabled"]:
                    s["target"], s["last"] = list(m.command), time.monotonic()

    def on_enable(m):
        setting("enable", int(m.data))
        with lock:
            s["enabled"] = bool(m.data)

    def on_ratio(m):
        setting("speed_ratio", m.data)
        with lock:
            s["ratio"] = min(1.0, max(0.0, m.data))

    def on_timeout(m):
        setting("timeout", m.data)
        with lock:
            s["timeout"] = m.data

    def on_gripper(m):
        setting("gripper", f"{m.command} {m.args}".replace(",", ";"))

    rospy.init_node("fake_baxter", disable_signals=False)
    limb = f"/robot/limb/{a.arm}"
    rospy.Subscriber(f"{limb}/joint_command", JointCommand, on_command, queue_size=10, tcp_nodelay=True)
    rospy.Subscriber("/robot/set_super_enable", Bool, on_enable)
    rospy.Subscriber(f"{limb}/set_speed_ratio", Float64, on_ratio)
    rospy.Subscriber(f"{limb}/joint_command_timeout", Float64, on_timeout)
    rospy.Subscriber(f"/robot/end_effector/{a.arm}_gripper/command", EndEffectorCommand, on_gripper)
    pub = rospy.Publisher("/robot/joint_states", JointState, queue_size=10, tcp_nodelay=True)
    dt = 0.01

    def tick():
        with lock:
            if s["last"] is not None and time.monotonic() - s["last"] > s["timeout"]:
                s["target"], s["last"] = list(s["q"]), None  # command timeout: hold here
            step_towards(s["q"], s["target"], [s["ratio"] * v for v in VMAX], dt)
            q = list(s["q"])
        publish_state(pub, names + other, q + [0.0] * 7, files["states"], q)

    run_at(dt, tick)

if __name__ == "__main__":
    main()
