"""The rosbridge link on ROS's usual controller topics, against the real ROS 1 master and rosbridge
(../shared/ros) and a rospy node playing a Panda (tests/ros_fake_panda.py): the joint states
matched by name in the driver's own order, the commands of a position controller
(Float64MultiArray) and of a trajectory controller (JointTrajectory), at the loop's rate and
within the limits, the arm holding when they stop, bad states refused and counted.

The machinery (tests/ros_machinery.py) skips, saying why, where ROS cannot be had.
"""

import shutil
import subprocess
import sys
import time
from contextlib import closing
from pathlib import Path

import numpy as np
import pytest
from ros_machinery import robot_node, running_bridge, stop_node, table, why_no_trajectory

from afford.errors import InputError
from afford.ik.robot import load_arm
from afford.live.realtime import make_ordinary, make_realtime
from afford.live.ros_topics import POSITION, TRAJECTORY, RosTopics, ros_arm
from afford.live.rosbridge_robot import RosbridgeRobot

pytestmark = pytest.mark.slow

FAKE = Path(__file__).with_name("ros_fake_panda.py")
PANDA = load_arm(None, "panda")
bridge = pytest.fixture(scope="module")(running_bridge)


@pytest.fixture(autouse=True)
def as_the_loop():
    """The test drives the link as `afford run`'s loop does: real-time where allowed (the link
    process it starts steps one priority under), so that it measures the link, not the host's load."""
    make_realtime()
    yield
    make_ordinary()


def _numbers(v) -> str:
    return " ".join(f"{x:.6f}" for x in v)


@pytest.fixture
def start_panda(bridge, tmp_path):
    """Starts the fake Panda (at its home) on a command type; returns its output folder."""
    nodes = []

    def start(kind: str = POSITION, command_topic: str = "", bad_every: int = 0) -> Path:
        out = tmp_path / f"panda{len(nodes)}"
        out.mkdir()
        topic = command_topic or RosTopics(command_type=kind).command_topic
        args = (f"--q0 {_numbers(PANDA.home)} --lower {_numbers(PANDA.lower)} --upper {_numbers(PANDA.upper)} "
                f"--vmax {_numbers(PANDA.vmax)} --kind {kind} --command-topic {topic} --bad-every {bad_every}")
        nodes.append(robot_node(bridge, FAKE, args, out, tmp_path / f"node{len(nodes)}.log"))
        return out

    yield start
    for node in nodes:
        stop_node(node)


def _link(bridge, topics: RosTopics | None = None, **kw) -> RosbridgeRobot:
    return RosbridgeRobot("127.0.0.1", bridge["port"], ros_arm("panda", "", PANDA.joint_names, topics), **kw)


def _drive(link: RosbridgeRobot, q0: np.ndarray, seconds: float) -> list[np.ndarray]:
    """Commands at 100 Hz (absolute deadlines): each joint on its own slow sine about q0."""
    sent, t0 = [], time.monotonic()
    for k in range(round(seconds * 100)):
        t = k * 0.01
        q = q0 + 0.3 * np.sin(2 * np.pi * 0.25 * t + np.arange(PANDA.n)) * (1 - np.cos(np.pi * min(t, 1.0))) / 2
        link.send(q, 0.0)
        sent.append(q)
        time.sleep(max(0.0, t0 + t + 0.01 - time.monotonic()))
    return sent


def _q(rows, key):
    return np.array([[float(r[f"{key}{i}"]) for i in range(PANDA.n)] for r in rows])


def _check_session(out: Path, link: RosbridgeRobot, sent: list[np.ndarray], ahead: float) -> None:
    """Every command arrived, in order, in the chain's joint order, at the loop rate and within
    the limits; the node's arm followed; after the close it holds the last command."""
    link.close()
    closed = time.time()
    time.sleep(0.5)
    cmds = table(out / "commands.csv")
    assert {(c["ok"], c["in_limits"]) for c in cmds} == {("1", "1")}
    assert {float(c["ahead"]) for c in cmds} == {ahead}
    qc, qs = _q(cmds, "c"), np.array(sent)
    # + the hold sent on close; less those sent before the node's subscription was connected
    # and those the link coalesced while it was held up (it sends the newest of a queue)
    assert len(cmds) >= 0.95 * len(sent) + 1
    j = 0
    for i, c in enumerate(qc[:-1]):  # each received command is the next sent one (6 decimals)
        while j < len(qs) and np.abs(qs[j] - c).max() > 2e-6:
            j += 1
        assert j < len(qs), f"received command {i} was never sent"
    assert np.abs(qc[-1] - qs[-1]).max() < 2e-6  # the last: the hold, where it was
    wall = np.array([float(c["wall"]) for c in cmds[:-1]])  # (less the hold)
    assert np.median(np.diff(wall)) == pytest.approx(0.01, abs=0.002) and np.diff(wall).max() < 0.1
    states = table(out / "states.csv")
    sw, sq = np.array([float(s["wall"]) for s in states]), _q(states, "q")
    after = sq[sw > closed + 0.1]
    assert len(after) > 20 and np.abs(after - after[0]).max() < 1e-9  # still: the controller holds
    assert np.abs(after[0] - qs[-1]).max() < 1e-6  # at the last command


def test_a_position_controller_gets_each_command_in_the_chains_order_and_the_state_by_name(bridge, start_panda):
    out = start_panda(POSITION)
    with closing(_link(bridge)) as link:
        st = link.read_state()  # the node publishes the joints shuffled among the fingers'
        assert st is not None and np.abs(st.q - PANDA.home).max() < 1e-9
        assert link.speed_ratio == 1.0  # the joint watch's model: a controller tracks its commands
        sent = _drive(link, st.q, 3.0)
        time.sleep(0.3)
        measured = link.read_state()
        assert np.abs(measured.q - sent[-1]).max() < 1e-3  # the arm followed, read back by name
        assert time.monotonic() - measured.received < 0.1 and link.bad_states == 0
        _check_session(out, link, sent, 0.0)


@pytest.mark.skipif(bool(why_no_trajectory()), reason=why_no_trajectory() or "-")
def test_a_trajectory_controller_gets_one_point_one_period_ahead_named_by_joint(bridge, start_panda):
    out = start_panda(TRAJECTORY, command_topic="/arm/trajectory")
    with closing(_link(bridge, RosTopics(command="/arm/trajectory", command_type=TRAJECTORY), period=0.01)) as link:
        sent = _drive(link, link.read_state().q, 3.0)
        _check_session(out, link, sent, 0.01)


def test_the_arm_holds_when_commands_stop_and_the_link_stays_up(bridge, start_panda):
    out = start_panda(POSITION)
    with closing(_link(bridge)) as link:
        sent = _drive(link, link.read_state().q, 1.5)
        stopped = time.time()
        time.sleep(1.0)  # no command: the input stopped, the loop lost its robot, or it is held up
        states = table(out / "states.csv")
        sw, sq = np.array([float(s["wall"]) for s in states]), _q(states, "q")
        still = sq[sw > stopped + 0.3]
        assert len(still) > 50 and np.abs(still - still[0]).max() < 1e-9
        assert np.abs(still[0] - sent[-1]).max() < 1e-6
        assert link.connected and time.monotonic() - link.read_state().received < 0.1


def test_states_lacking_a_joint_or_holding_a_nan_are_refused_and_counted(bridge, start_panda):
    out = start_panda(POSITION, bad_every=4)
    with closing(_link(bridge)) as link:
        bad_before, made_before = link.bad_states, int((out / "bad.txt").read_text())
        t0, seen = time.monotonic(), []
        while time.monotonic() - t0 < 2.0:
            seen.append(link.read_state().q)
            time.sleep(0.005)
        bad, made = link.bad_states - bad_before, int((out / "bad.txt").read_text()) - made_before
        assert made >= 40 and 0.8 * made <= bad <= made + 2  # (a state or two may be on its way)
        assert np.isfinite(np.array(seen)).all() and time.monotonic() - link.read_state().received < 0.1


def test_a_topic_without_the_arms_joint_states_is_refused_saying_which(bridge, start_panda):
    start_panda(POSITION)
    with pytest.raises(InputError, match=r"no /somewhere_else \(sensor_msgs/JointState\) with the arm's joints "
                                         r"\(panda_joint1, .*panda_joint7\) within 1 s.*--state-topic"):
        _link(bridge, RosTopics(state="/somewhere_else"), state_wait=1.0)
    # ROS 2's type names on this ROS 1 bridge: it cannot subscribe, and says so as the same refusal
    with pytest.raises(InputError, match=r"\(sensor_msgs/msg/JointState\).*--ros-version 2"):
        _link(bridge, RosTopics(ros_version=2), state_wait=1.0)


# -- afford run, end to end -------------------------------------------------------------------

KITCHEN_PANDA = "scenes/kitchen_panda.yaml"
EXE = shutil.which("afford", path=str(Path(sys.executable).parent))


def test_afford_run_drives_the_panda_kitchen_through_rosbridge(bridge, start_panda, tmp_path):
    op = subprocess.run([EXE, "operator", KITCHEN_PANDA, "--task", "grasp lid; cover pot; release",
                         "-o", str(tmp_path / "op.csv")], capture_output=True, text=True, timeout=120, check=False)
    assert op.returncode == 0, op.stderr
    out = start_panda(POSITION)
    res = subprocess.run([EXE, "run", KITCHEN_PANDA, "--input", f"replay:{tmp_path / 'op.csv'}", "--robot",
                          bridge["url"], "--seconds", "8", "-o", str(tmp_path / "live.csv")],
                         capture_output=True, text=True, timeout=120, check=False)
    done = time.time()
    assert res.returncode == 0, res.stderr
    assert "ended: time limit" in res.stdout and "INTERACTION(lid, pot)" in res.stdout
    assert "robot states refused: 0" in res.stdout
    time.sleep(0.5)
    log = [r for r in table(tmp_path / "live.csv") if r["sent"] == "1"]
    cmds = table(out / "commands.csv")
    assert {(c["ok"], c["in_limits"]) for c in cmds} == {("1", "1")}  # seven values, within the limits
    assert len(cmds) >= 0.95 * len(log) + 1
    qc, ql = _q(cmds, "c"), _q(log, "q")
    assert np.abs(qc[-1] - ql[-1]).max() < 2e-6  # the session's last command, held
    j = 0
    for i, c in enumerate(qc[:-1]):  # each received command is the next logged one, in the chain's order
        while j < len(ql) and np.abs(ql[j] - c).max() > 2e-6:
            j += 1
        assert j < len(ql), f"received command {i} was never sent"
    wall = np.array([float(c["wall"]) for c in cmds[:-1]])
    assert np.median(np.diff(wall)) == pytest.approx(0.01, abs=0.002)
    states = table(out / "states.csv")
    sw, sq = np.array([float(s["wall"]) for s in states]), _q(states, "q")
    after = sq[sw > done + 0.2]
    assert len(after) > 20 and np.abs(after - after[0]).max() < 1e-9 and np.abs(after[0] - qc[-1]).max() < 1e-6
