"""`afford run` against the real middleware: a ROS 1 master and rosbridge (../shared/ros), a
rospy node playing Baxter's arm (tests/ros_fake_baxter.py), and checks from the robot side.

The machinery (tests/ros_machinery.py) skips, saying why, where ROS cannot be had.
"""

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from ros_machinery import free_port, lines, robot_node, running_bridge, stop_node, table

pytestmark = pytest.mark.slow

FAKE = Path(__file__).with_name("ros_fake_baxter.py")
EXE = shutil.which("afford", path=str(Path(sys.executable).parent))
KITCHEN = "scenes/kitchen.yaml"
OPERATOR = "scenes/recordings/kitchen_operator.csv"
_lines, _table, _free_port = lines, table, free_port
bridge = pytest.fixture(scope="module")(running_bridge)


@pytest.fixture
def robot(bridge, tmp_path, left_ik):
    """The fake Baxter node, at the IK's neutral pose; yields its output folder."""
    out = tmp_path / "robot"
    out.mkdir()
    q0 = " ".join(f"{v:.6f}" for v in left_ik.q_neutral)
    node = robot_node(bridge, FAKE, f"--q0 {q0}", out, tmp_path / "node.log")
    yield out
    stop_node(node)


def _run(bridge, tmp_path, *args, timeout=120):
    return subprocess.run([EXE, "run", KITCHEN, "--robot", bridge["url"], "-o", str(tmp_path / "live.csv"), *args],
                          capture_output=True, text=True, timeout=timeout, check=False)


def _q(rows, key="q"):
    return np.array([[float(r[f"{key}{i}"]) for i in range(7)] for r in rows])


def test_a_replay_drives_the_robot_through_rosbridge_at_the_loop_rate(bridge, robot, tmp_path, left_ik):
    res = _run(bridge, tmp_path, "--input", f"replay:{OPERATOR}", "--seconds", "7", "--speed-ratio", "1")
    assert res.returncode == 0, res.stderr
    assert "ended: time limit" in res.stdout
    done = time.time()
    time.sleep(0.8)  # the robot's command timeout passes: it must be holding now
    settings = {(r["topic"], r["value"]) for r in _table(robot / "settings.csv")}
    assert {("enable", "1"), ("speed_ratio", "1.0"), ("timeout", "0.2")} <= settings
    log = [r for r in _table(tmp_path / "live.csv") if r["sent"] == "1"]
    cmds = _table(robot / "commands.csv")
    # every command arrived, as position mode with the arm's seven names, in the order sent
    assert {(c["mode"], c["names_ok"]) for c in cmds} == {("1", "1")}
    assert len(cmds) >= 0.97 * len(log) + 1  # + the hold sent on close
    qc, ql = _q(cmds, "c"), _q(log)
    j = 0
    for i, c in enumerate(qc[:-1]):  # each received command is the next logged one (6 decimals)
        while j < len(ql) and np.abs(ql[j] - c).max() > 2e-6:
            j += 1
        assert j < len(ql), f"received command {i} was never sent"
    assert np.abs(qc[-1] - ql[-1]).max() < 2e-6  # the last one: hold where it was
    # at the loop rate: 100 Hz over the session, no long silence
    wall = np.array([float(c["wall"]) for c in cmds])
    span = float(log[-1]["wall"]) - float(log[0]["wall"])  # the loop's own schedule
    rate = (len(cmds) - 2) / span  # (less the first interval and the hold sent on close)
    assert 95 <= rate <= 101 and np.median(np.diff(wall)) == pytest.approx(0.01, abs=0.002)
    assert np.diff(wall).max() < 0.1
    # within the limits of position and speed
    ik = left_ik
    assert (qc >= ik.lower - 1e-9).all() and (qc <= ik.upper + 1e-9).all()
    assert (np.abs(np.diff(qc, axis=0)) <= ik.vmax * 0.01 * 2 + 1e-9).all()  # one tick (two if one was lost)
    # the robot followed the constrained reference: its measured joints, through FK, near cref
    states = _table(robot / "states.csv")
    sw, sq = np.array([float(s["wall"]) for s in states]), _q(states)
    lw = np.array([float(r["wall"]) for r in log])
    cref = np.array([[float(r[f"cref_{a}"]) for a in "xyz"] for r in log])
    idx = np.clip(np.searchsorted(sw, lw + 0.03), 0, len(sw) - 1)  # 3 ticks of transport and motion
    err = np.array([np.linalg.norm(ik.fk(sq[k])[0] - c) for k, c in zip(idx, cref)])
    assert np.median(err) < 0.005 and np.percentile(err, 95) < 0.02, (np.median(err), np.percentile(err, 95))
    # the gripper closed on the lid (the recording closes it at 3.2 s) through EndEffectorCommand
    grips = [r for r in _table(robot / "settings.csv") if r["topic"] == "gripper"]
    assert any('"position": 0.0' in g["value"] and g["value"].startswith("go") for g in grips)
    # and after the session the arm holds: no joint moves once the command timeout has passed
    after = sq[sw > done + 0.3]
    assert len(after) > 20 and np.abs(after - after[0]).max() < 1e-9
    assert np.abs(after[0] - qc[-1]).max() < 1e-3


def test_stopping_the_input_leaves_the_arm_holding(bridge, robot, tmp_path):
    port = _free_port()
    run = subprocess.Popen([EXE, "run", KITCHEN, "--robot", bridge["url"], "--input", f"udp://127.0.0.1:{port}",
                            "--seconds", "5", "--speed-ratio", "1", "-o", str(tmp_path / "live.csv")],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    end = time.monotonic() + 60
    while time.monotonic() < end and len(_lines(tmp_path / "live.csv")) < 50:
        time.sleep(0.05)  # the loop is up, holding (no sample yet)
    sender = subprocess.run([EXE, "send", "--to", f"udp://127.0.0.1:{port}",
                             "--circle", "--seconds", "1.5"], capture_output=True, text=True, timeout=60, check=False)
    assert sender.returncode == 0, sender.stderr
    stopped = time.time()
    _out, err = run.communicate(timeout=60)
    assert run.returncode == 0, err
    assert "input stale" in err and "input back" in err
    cmds = _table(robot / "commands.csv")
    wall, qc = np.array([float(c["wall"]) for c in cmds]), _q(cmds, "c")
    moving = qc[(wall > stopped - 1.0) & (wall < stopped)]
    assert np.abs(np.diff(moving, axis=0)).max() > 1e-4  # the circle moved the arm
    held = qc[wall > stopped + 0.4]  # stale after 0.25 s: the same command, still at the loop rate
    assert len(held) > 100 and np.abs(held - held[0]).max() == 0.0
    states = _table(robot / "states.csv")
    sw, sq = np.array([float(s["wall"]) for s in states]), _q(states)
    still = sq[(sw > stopped + 0.5) & (sw < wall[-1])]
    assert len(still) > 50 and np.abs(still - still[0]).max() < 1e-9


def test_dry_run_reads_the_robot_and_sends_nothing(bridge, robot, tmp_path):
    began = time.time()
    res = _run(bridge, tmp_path, "--input", f"replay:{OPERATOR}", "--seconds", "2", "--dry-run")
    assert res.returncode == 0, res.stderr
    assert "dry run: nothing sent" in res.stdout
    time.sleep(0.3)
    assert _table(robot / "commands.csv") == []
    # (the bridge may still hold an earlier session's latched settings; none may come from this one)
    assert [r for r in _table(robot / "settings.csv") if float(r["wall"]) > began] == []
    assert len(_table(tmp_path / "live.csv")) > 150


def _link_of(pid: int) -> int | None:
    """The rosbridge link process that afford process `pid` started, if it runs."""
    for d in Path("/proc").iterdir():
        try:
            stat = (d / "stat").read_text()
            cmd = (d / "cmdline").read_bytes()
        except (OSError, ValueError):
            continue
        if int(stat.rsplit(")", 1)[1].split()[1]) == pid and b"afford.live.rosbridge_link" in cmd:
            return int(d.name)
    return None


def _start_session(bridge, robot, tmp_path, commands=300):
    run = subprocess.Popen([EXE, "run", KITCHEN, "--robot", bridge["url"], "--input", f"replay:{OPERATOR}",
                            "--seconds", "30", "--speed-ratio", "1", "-o", str(tmp_path / "live.csv")],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    end = time.monotonic() + 60
    while time.monotonic() < end and len(_lines(robot / "commands.csv")) < commands:
        time.sleep(0.05)
    link = _link_of(run.pid)
    assert link is not None, "no rosbridge link process under the session"
    return run, link


def _gone(pid: int, within: float) -> bool:
    end = time.monotonic() + within
    while time.monotonic() < end:
        stat = Path(f"/proc/{pid}/stat")
        if not stat.exists() or stat.read_text().rsplit(")", 1)[1].split()[0] == "Z":
            return True
        time.sleep(0.02)
    return False


def test_the_link_process_dying_ends_the_session_saying_so(bridge, robot, tmp_path):
    run, link = _start_session(bridge, robot, tmp_path)
    os.kill(link, signal.SIGKILL)
    killed = time.time()
    _out, err = run.communicate(timeout=30)
    assert run.returncode == 1 and "robot lost: the link process ended (exit -9)" in err, err[-2000:]
    assert "Traceback" not in err
    time.sleep(0.6)
    states = _table(robot / "states.csv")
    sw, sq = np.array([float(s["wall"]) for s in states]), _q(states)
    still = sq[sw > killed + 0.3]  # nothing more was sent: after its command timeout the arm holds
    assert len(still) > 20 and np.abs(still - still[0]).max() < 1e-9


def test_a_killed_session_takes_its_link_with_it_and_the_arm_holds(bridge, robot, tmp_path):
    run, link = _start_session(bridge, robot, tmp_path)
    run.kill()  # SIGKILL: no clean-up in afford's process at all
    run.communicate(timeout=30)
    killed = time.time()
    assert _gone(link, 5.0), "the link process outlived the session"
    time.sleep(0.5)
    cmds = _table(robot / "commands.csv")
    assert max(float(c["wall"]) for c in cmds) < killed + 0.2  # it sent at most its hold, then stopped
    states = _table(robot / "states.csv")
    sw, sq = np.array([float(s["wall"]) for s in states]), _q(states)
    still = sq[sw > killed + 0.3]
    assert len(still) > 20 and np.abs(still - still[0]).max() < 1e-9


def test_a_stalled_link_never_holds_up_the_loop(bridge, robot):
    from afford.live.rosbridge_robot import RosbridgeRobot

    link = RosbridgeRobot("127.0.0.1", bridge["port"], "left", speed_ratio=1.0)
    try:
        st = link.read_state()
        assert st is not None and st.q.shape == (7,)
        child = _link_of(os.getpid())
        assert child is not None
        os.kill(child, signal.SIGSTOP)  # e.g. descheduled for seconds
        try:
            t0 = time.monotonic()
            for _ in range(3000):  # 30 s of commands: far more than the pipe holds
                link.send(st.q, 0.0)
            took = time.monotonic() - t0
        finally:
            os.kill(child, signal.SIGCONT)
        assert took < 1.0 and link.dropped > 0  # frames that found no room were dropped, not waited for
        assert link.connected
    finally:
        link.close()
    assert link.lost == "closed"


def test_killing_the_bridge_stops_the_loop_and_leaves_the_arm_holding(bridge, robot, tmp_path):
    run = subprocess.Popen([EXE, "run", KITCHEN, "--robot", bridge["url"], "--input", f"replay:{OPERATOR}",
                            "--seconds", "30", "--speed-ratio", "1", "-o", str(tmp_path / "live.csv")],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    end = time.monotonic() + 60
    while time.monotonic() < end and len(_lines(robot / "commands.csv")) < 300:
        time.sleep(0.05)
    pid = int((bridge["dir"] / "rosbridge.pid").read_text())
    os.killpg(pid, signal.SIGKILL)  # the bridge dies at once (it runs in its own session)
    killed = time.time()
    _out, err = run.communicate(timeout=30)
    took = time.time() - killed
    assert run.returncode == 1 and "robot lost" in err and "stopped sending" in err, err
    assert took < 5.0 and "Traceback" not in err, (took, err[-2000:])
    time.sleep(0.6)
    states = _table(robot / "states.csv")
    sw, sq = np.array([float(s["wall"]) for s in states]), _q(states)
    still = sq[sw > killed + 0.3]  # after the command timeout the robot holds where it was
    assert len(still) > 20 and np.abs(still - still[0]).max() < 1e-9
