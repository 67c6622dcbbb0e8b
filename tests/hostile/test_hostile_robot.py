"""`afford run`'s robot side, log and notices against what a hostile bridge, input or disk does.

A rosbridge server written for the tests (hostile_rosbridge) sends what the real one cannot:
joint states with 401-digit integers, an arm 0.5 rad away from its commands, a joint past
its limit. The CLI is called as a user calls it for outputs over inputs and logs that cannot
be written (at the start: /dev/full; mid-session: a full tmpfs, a file-size limit).
"""

from __future__ import annotations

import csv
import json
import os
import re
import resource
import shutil
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from hostile_rosbridge import HostileBridge

from afford.cli import cli
from afford.cli.common import run_guarded
from afford.cli.live_endpoints import open_input
from afford.ik import ArmIK
from afford.live.joint_watch import TRACK_TICKS, JointWatch
from afford.live.live_loop import run_live
from afford.live.live_types import Sample
from afford.live.rosbridge_link import arm_positions
from afford.live.sim_robot import SimRobot
from afford.runtime.supervisor import Supervisor
from afford.sim.replay_log import log_columns

KITCHEN = "scenes/kitchen.yaml"
OPERATOR = "scenes/recordings/kitchen_operator.csv"
EXE = shutil.which("afford", path=str(Path(sys.executable).parent))
NAMES = tuple(f"left_{j}" for j in ("s0", "s1", "e0", "e1", "w0", "w1", "w2"))
FULL_DISK = "cannot write the log (No space left on device); the disk is full"


@pytest.fixture(scope="module")
def ik() -> ArmIK:
    return ArmIK(arm="left")


def run(args: list[str], capsys) -> tuple[int, str, str]:
    code = run_guarded(cli, args)
    out = capsys.readouterr()
    return code, out.out, out.err


def run_on(bridge: HostileBridge, tmp_path: Path, capsys, seconds: float = 2.5) -> tuple[int, str, str]:
    return run(["run", KITCHEN, "--input", f"replay:{OPERATOR}", "--robot", f"rosbridge://127.0.0.1:{bridge.port}",
                "--seconds", str(seconds), "--no-realtime", "-q", "-o", str(tmp_path / "live.csv")], capsys)


def positions(q: list[float]) -> str:
    return json.dumps(q)


# -- the joint-state reader ------------------------------------------------------------------

@pytest.mark.parametrize("value", [10**400, -(10**400), 2**1024, 1e308, float("inf"), float("nan"), 10.5,
                                   "0.1", None, [0.1], True])
def test_a_joint_position_that_is_not_a_number_in_range_makes_the_state_unusable(value) -> None:
    msg = {"name": list(NAMES), "position": [value, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0]}
    assert arm_positions(msg, NAMES, {}) is None


def test_a_reading_past_a_limit_but_still_an_angle_reaches_the_watch() -> None:
    msg = {"name": list(NAMES), "position": [3.5, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0]}
    assert arm_positions(msg, NAMES, {})[0] == 3.5  # past s0's 1.70: the watch names it


@pytest.mark.slow  # a live session through a bridge: several seconds
def test_huge_integers_in_joint_states_are_refused_counted_and_the_session_goes_on(ik, tmp_path, capsys) -> None:
    def lie(k: int, q: list[float]) -> str:  # every other state, s0 a 401-digit integer
        return "[" + "9" * 401 + ", " + positions(q[1:])[1:] if k % 2 else positions(q)

    with HostileBridge(ik.q_neutral.tolist(), lie) as bridge:
        code, out, err = run_on(bridge, tmp_path, capsys)
    assert code == 0, err
    assert "ended: time limit" in out and "Traceback" not in out + err and "internal" not in out + err
    refused = int(out.split("robot states refused: ")[1].split()[0])
    assert refused >= 50 and bridge.lies >= refused  # the link counted what it refused
    notices = [m for m in err.splitlines() if "joint state(s) refused" in m]
    assert 1 <= len(notices) <= 4  # at most once a second, each with its count
    assert sum(int(m.split(": ")[1].split()[0]) for m in notices) <= refused
    sent = int(out.split("commands sent: ")[1].split(";")[0])
    assert sent >= 200  # the loop went on sending all along (2.5 s at 100 Hz, a few periods lost to load)
    assert len(bridge.commands) >= sent / 2  # and they reached the bridge (the link sends the newest of a queue)


# -- the watch on the measured joints --------------------------------------------------------

@pytest.mark.slow  # a live session through a bridge: several seconds
def test_a_bridge_reporting_the_arm_half_a_radian_away_ends_the_session_as_robot_lost(ik, tmp_path, capsys) -> None:
    def lie(k: int, q: list[float]) -> str:
        return positions([q[0] + 0.5, *q[1:]]) if k >= 50 else positions(q)

    with HostileBridge(ik.q_neutral.tolist(), lie) as bridge:
        code, out, err = run_on(bridge, tmp_path, capsys, seconds=10)
    assert code == 1 and "Traceback" not in out + err
    # 0.5 rad, plus the tick or two the fake arm lags its command by under load
    assert re.search(r"ended: robot lost: the measured left_s0 is 0\.5\d\d rad from its command", out), out
    assert "stopped sending; the arm holds its last command" in err
    after = bridge.commands[50:]
    assert len(after) <= TRACK_TICKS + 90  # a tenth of a second of lies and the link's latency (under load up to a second), not the 10 s asked
    assert bridge.commands[-1] == bridge.commands[-2]  # the close repeats the last command: the arm holds there


@pytest.mark.slow  # a live session through a bridge: several seconds
def test_a_bridge_reporting_a_joint_past_its_limit_ends_the_session_naming_it(ik, tmp_path, capsys) -> None:
    def lie(k: int, q: list[float]) -> str:
        return positions([*q[:3], -0.3, *q[4:]]) if k >= 50 else positions(q)  # e1's lower limit is -0.05

    with HostileBridge(ik.q_neutral.tolist(), lie) as bridge:
        code, out, err = run_on(bridge, tmp_path, capsys, seconds=10)
    assert code == 1 and "Traceback" not in out + err
    assert "robot lost: the measured left_e1 = -0.300 rad is beyond its limits [-0.050, 2.618]" in out
    assert len(bridge.commands[50:]) <= 15


class DriftingRobot(SimRobot):
    """A sim robot whose measured s0 is `offset` away from the command after `after` reads."""

    description = "drifting"

    def __init__(self, q0, after: int, offset: float):
        super().__init__(q0)
        self.reads, self.after, self.offset = 0, after, offset

    def read_state(self):
        self.reads += 1
        st = super().read_state()
        if self.reads > self.after:
            st = st._replace(q=st.q + np.array([self.offset, 0, 0, 0, 0, 0, 0]))
        return st


class StillInput:
    description = "still"
    bad, last_problem, finished = 0, "", False

    def __init__(self, x):
        self.x = np.asarray(x)

    def poll(self, now):
        return Sample(self.x, 0.0, now)

    def close(self):
        pass


def test_the_loop_stops_sending_within_a_tenth_of_a_second_of_a_drift() -> None:
    sup = Supervisor(KITCHEN)
    robot = DriftingRobot(sup.q, after=30, offset=0.5)
    res = run_live(sup, StillInput(sup.ee), robot, seconds=3.0)
    assert res.robot_lost and "left_s0 is 0.500 rad from its command" in res.ended
    assert robot.sent == 30 + TRACK_TICKS  # the ticks that read the drift sent, then nothing
    sup.reset()
    small = DriftingRobot(sup.q, after=30, offset=0.04)  # within the settling tolerance: goes on
    assert run_live(sup, StillInput(sup.ee), small, seconds=0.6).ended == "time limit"


def commands(vmax: np.ndarray, dt: float, seconds: float, q0: np.ndarray) -> np.ndarray:
    """Commands moving each joint at its full speed limit, reversing every 0.7 s, and pausing."""
    t = np.arange(0.0, seconds, dt)
    sign = np.where((t // 0.7) % 3 == 2, 0.0, np.where((t // 0.7) % 2 == 0, 1.0, -1.0))
    return q0 + np.cumsum(sign[:, None] * vmax[None, :] * dt, axis=0)


def follower(cmds: np.ndarray, q0: np.ndarray, speed: np.ndarray, dt: float, delay: int) -> np.ndarray:
    """Baxter's position mode as ros_fake_baxter plays it: towards the command `delay` ticks
    old, at most `speed` [rad/s]."""
    q, out = q0.copy(), []
    for k in range(len(cmds)):
        target = cmds[k - delay] if k >= delay else q0
        q = q + np.clip(target - q, -speed * dt, speed * dt)
        out.append(q.copy())
    return np.array(out)


def first_trip(watch: JointWatch, cmds: np.ndarray, measured: np.ndarray, dt: float) -> str:
    for k in range(len(cmds)):
        why = watch.check(k * dt, measured[k - 1] if k else measured[0])  # the state read before this tick's command
        if why:
            return f"tick {k}: {why}"
        watch.sent(cmds[k])
    return ""


@pytest.mark.parametrize("baxter_vmax", [(1.5,) * 4 + (4.0,) * 3, (2.0,) * 4 + (4.0,) * 3])  # the URDF's, the fake's
def test_an_arm_following_at_speed_ratio_0_3_with_latency_and_noise_never_trips_the_watch(ik, baxter_vmax) -> None:
    dt, q0 = 0.01, np.zeros(7) + [0, 0, 0, 1.0, 0, 1.0, 0]
    cmds = np.clip(commands(ik.vmax, dt, 20.0, q0), ik.lower + 0.05, ik.upper - 0.05)
    rng = np.random.default_rng(1)
    arm = follower(cmds, q0, 0.3 * np.asarray(baxter_vmax), dt, delay=10)  # 0.1 s of command queue
    arm += rng.normal(0.0, 0.005, arm.shape)  # the encoders and the controller's settling
    watch = JointWatch(q0, ik.lower, ik.upper, ik.vmax, NAMES, speed_ratio=0.3)
    assert first_trip(watch, cmds, arm, dt) == ""
    instant = JointWatch(q0, ik.lower, ik.upper, ik.vmax, NAMES, speed_ratio=0.3)
    assert first_trip(instant, cmds, cmds, dt) == ""  # the sim robot: the command is the state


def test_an_arm_that_falls_behind_its_speed_trips_the_watch(ik) -> None:
    dt, q0 = 0.01, np.zeros(7) + [0, 0, 0, 1.0, 0, 1.0, 0]
    cmds = np.clip(commands(ik.vmax, dt, 5.0, q0), ik.lower + 0.05, ik.upper - 0.05)
    slow = follower(cmds, q0, 0.1 * ik.vmax, dt, delay=10)  # a third of the speed it was set to
    watch = JointWatch(q0, ik.lower, ik.upper, ik.vmax, NAMES, speed_ratio=0.3)
    assert "from its command" in first_trip(watch, cmds, slow, dt)


def test_a_dry_run_checks_only_the_limits(ik) -> None:
    q0 = np.zeros(7) + [0, 0, 0, 1.0, 0, 1.0, 0]
    watch = JointWatch(q0, ik.lower, ik.upper, ik.vmax, NAMES, track=False)
    for k in range(50):  # nothing sent: an arm moved by someone else is not this session's to judge
        assert watch.check(k * 0.01, q0 + 0.5) == ""
    assert "left_e1 = -0.300 rad is beyond its limits" in watch.check(0.5, q0 + [0, 0, 0, -1.3, 0, 0, 0])


# -- notices of refused input ----------------------------------------------------------------

def test_a_flood_of_bad_datagrams_gives_one_notice_a_second_with_counts() -> None:
    sup = Supervisor(KITCHEN)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    inp = open_input(f"udp://127.0.0.1:{port}")
    stop = threading.Event()

    def flood() -> None:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as out:
            while not stop.is_set():
                for _ in range(20):
                    out.sendto(b'{"t": 0, "x": "left"}', ("127.0.0.1", port))
                time.sleep(0.002)

    sender = threading.Thread(target=flood)
    sender.start()
    said: list[str] = []
    try:
        res = run_live(sup, inp, SimRobot(sup.q), seconds=2.5, report=said.append)
    finally:
        stop.set()
        sender.join()
        inp.close()
    refused = [m for m in said if "input(s) refused" in m]
    assert res.bad_input >= 1000  # a flood, not a trickle
    assert 2 <= len(refused) <= 5  # one a second (and the rest at the end), not one a datagram
    assert sum(int(m.split(": ")[1].split()[0]) for m in refused) == res.bad_input
    assert all("(last: " in m for m in refused)


# -- outputs over inputs, logs that cannot be written ----------------------------------------

@pytest.mark.parametrize("which", ["scene", "recording", "model"])
def test_run_refuses_to_write_its_log_over_an_input(which, tmp_path, capsys) -> None:
    scene, rec, model = tmp_path / "kitchen.yaml", tmp_path / "rec.csv", tmp_path / "model.json"
    shutil.copy(KITCHEN, scene)
    shutil.copy(OPERATOR, rec)
    model.write_text("{}", encoding="utf-8")
    out = {"scene": scene, "recording": rec, "model": model}[which]
    before = out.read_bytes()
    code, _out, err = run(["run", str(scene), "--input", f"replay:{rec}", "--intent", str(model),
                           "-o", str(out)], capsys)
    assert code == 2 and f"-o names the {which} this command reads; give another path" in err
    assert out.read_bytes() == before and "Traceback" not in err


def test_a_log_to_dev_full_is_refused_at_the_start_with_exit_2(tmp_path, capsys) -> None:
    code, _out, err = run(["run", KITCHEN, "--input", f"replay:{OPERATOR}", "--seconds", "1", "--no-realtime",
                           "-o", "/dev/full"], capsys)
    assert code == 2 and FULL_DISK in err and "Traceback" not in err


def assert_ended_in_order_without_its_log(res: subprocess.CompletedProcess, log: Path, problem: str) -> None:
    assert res.returncode == 0, res.stderr
    assert "Traceback" not in res.stdout + res.stderr
    assert "ended: time limit" in res.stdout and "ticks 400" in res.stdout  # the session went on to its end
    assert f"logging stopped: {problem}" in res.stderr and f"(stopped early: {problem}" in res.stdout
    with log.open(newline="") as f:
        rows = list(csv.reader(f))
    assert 10 < len(rows) < 400 and all(len(r) == len(rows[0]) for r in rows)  # cut at a whole row
    assert rows[0][:len(log_columns(7))] == log_columns(7)


@pytest.mark.slow  # a 4 s session in a subprocess
@pytest.mark.skipif(os.geteuid() != 0 or shutil.which("unshare") is None,
                    reason="mounting a small tmpfs (in a private mount namespace) needs root and unshare")
def test_a_disk_that_fills_mid_session_stops_the_log_and_the_session_ends_in_order(tmp_path) -> None:
    disk = tmp_path / "disk"
    disk.mkdir()
    log = disk / "live.csv"
    script = (f'mount -t tmpfs -o size=64k tmpfs "{disk}" && "{EXE}" run {KITCHEN} --input replay:{OPERATOR} '
              f'--seconds 4 --no-realtime -q -o "{log}"; code=$?; cp "{log}" "{tmp_path}/kept.csv"; exit $code')
    res = subprocess.run(["unshare", "-m", "sh", "-c", script], capture_output=True, text=True, timeout=120,
                         check=False)
    assert_ended_in_order_without_its_log(res, tmp_path / "kept.csv", FULL_DISK)


def _limit_file_size() -> None:
    resource.setrlimit(resource.RLIMIT_FSIZE, (48_000, 48_000))  # Python ignores SIGXFSZ: writes fail with EFBIG


@pytest.mark.slow  # a 4 s session in a subprocess
def test_a_log_that_hits_the_file_size_limit_stops_and_the_session_ends_in_order(tmp_path) -> None:
    log = tmp_path / "live.csv"
    res = subprocess.run([EXE, "run", KITCHEN, "--input", f"replay:{OPERATOR}", "--seconds", "4", "--no-realtime",
                          "-q", "-o", str(log)], capture_output=True, text=True, timeout=120, check=False,
                         preexec_fn=_limit_file_size)
    assert_ended_in_order_without_its_log(res, log, "cannot write the log (File too large)")
