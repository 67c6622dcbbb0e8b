"""`afford run` without ROS: the message, the schedule, the loop's safety rules, UDP from
another process, signals and the session log."""

import csv
import json
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from cli_in_process import afford
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.cli.live_endpoints import open_input
from afford.live import deadline_clock, live_loop, sim_robot
from afford.live.deadline_clock import DeadlineClock
from afford.live.hand_message import MAX_BYTES, MessageError, parse_message
from afford.live.live_loop import run_live
from afford.live.live_types import Sample
from afford.live.session_log import LOOP_COLUMNS
from afford.live.sim_robot import SimRobot
from afford.runtime.supervisor import Supervisor
from afford.sim.replay_log import log_columns

KITCHEN = "scenes/kitchen.yaml"
OPERATOR = "scenes/recordings/kitchen_operator.csv"
SKELETON = "scenes/recordings/kitchen_skeleton.csv"
EXE = shutil.which("afford", path=str(Path(sys.executable).parent))


@pytest.fixture(scope="module")
def sup(kitchen_spec, left_ik):
    return Supervisor(kitchen_spec, ik=left_ik)


# -- the message ---------------------------------------------------------------------------

def test_hand_and_skeleton_messages_give_the_hand_in_the_base_frame():
    m = parse_message(b'{"t": 1.5, "x": 0.6, "y": 0.2, "z": 0.1, "gripper": 1}')
    assert m.t == 1.5 and np.allclose(m.x, [0.6, 0.2, 0.1]) and m.gripper == 1.0
    with open(SKELETON) as f:  # a skeleton row, as a tracker would send it, gives the operator's hand
        row = next(csv.DictReader(f))
    with open(OPERATOR) as f:
        hand = next(csv.DictReader(f))
    m = parse_message(json.dumps({k: float(v) for k, v in row.items()}).encode())
    assert np.abs(m.x - [float(hand[a]) for a in "xyz"]).max() < 1e-4


@pytest.mark.parametrize("data, why", [
    (b"x" * (MAX_BYTES + 1), "more than"),
    (b'{"t": "\xff\xfe"}', "not UTF-8"),
    (b"{", "not JSON"),
    (b"[" * 3000 + b"]" * 3000, "more than"),
    (b'{"t": ' + b"[" * 1500 + b"]" * 1500 + b"}", "not a flat object"),  # deep nesting: refused unparsed
    (b'{"t": [' + b",".join([b"1e5"] * 900) + b"]}", "not a flat object"),  # costly to parse: refused unparsed
    (b'{"t": 0, "x": 0.6, "y": 0.2, "z": 0.1, "gripper": 0', "not JSON"),
    (b"[1, 2]", "expected an object"),
    (b"\xff\xfe", "expected an object"),  # refused by its first byte, before any decoding
    (b'{"t": 0, "x": 0.6, "y": 0.2, "z": 0.1}', "missing: gripper"),
    (b'{"t": 0, "x": 0.6, "y": 0.2, "z": 0.1, "gripper": 0, "w": 1}', "unknown: w"),
    (b'{"t": 0, "x": NaN, "y": 0.2, "z": 0.1, "gripper": 0}', "x is not finite"),
    (b'{"t": 0, "x": true, "y": 0.2, "z": 0.1, "gripper": 0}', "x must be a number"),
    (b'{"t": 0, "x": "0.6", "y": 0.2, "z": 0.1, "gripper": 0}', "x must be a number"),
    (b'{"t": -1, "x": 0.6, "y": 0.2, "z": 0.1, "gripper": 0}', "negative"),
    (b'{"t": 0, "x": 0.6, "y": 0.2, "z": 0.1, "gripper": 2}', "outside [0, 1]"),
])
def test_bad_messages_are_refused_with_a_reason(data, why):
    with pytest.raises(MessageError, match=".*" + __import__("re").escape(why)):
        parse_message(data)


@settings(max_examples=300, deadline=None)
@given(st.one_of(st.binary(max_size=200), st.recursive(
    st.none() | st.booleans() | st.floats() | st.integers() | st.text(max_size=5),
    lambda c: st.lists(c, max_size=4) | st.dictionaries(st.sampled_from(["t", "x", "y", "z", "gripper", "ls_x"]), c, max_size=6),
    max_leaves=12).map(lambda v: json.dumps(v).encode())))
def test_any_datagram_is_a_finite_sample_or_a_message_error(data):
    try:
        m = parse_message(data)
    except MessageError:
        return
    assert np.all(np.isfinite(m.x)) and m.x.shape == (3,) and 0 <= m.gripper <= 1 and m.t >= 0


# -- the schedule --------------------------------------------------------------------------

class FakeTime:
    """The `time` of the live loop's modules, driven by the test: every wake-up is 0.2 ms late,
    and a tick's own work takes no time unless the test says so (`work`). The loop's timing
    rules are then checked exactly, whatever else the host is doing."""

    def __init__(self):
        self.now = 100.0  # [s] the monotonic clock
        self.cpu = 0.0  # [s] the loop thread's CPU time

    def monotonic(self):
        return self.now

    def perf_counter(self):
        return self.now

    def perf_counter_ns(self):
        return round(self.now * 1e9)

    def thread_time_ns(self):
        return round(self.cpu * 1e9)

    def time(self):
        return 1.7e9 + self.now

    def sleep(self, s):
        assert s >= 0
        self.now += s + 0.0002

    def work(self, s, on_cpu):
        """`s` seconds pass inside a tick: on the loop's CPU, or off it (the host took it)."""
        self.now += s
        self.cpu += s if on_cpu else 0.0


@pytest.fixture
def fake_time(monkeypatch):
    """The schedule, the loop and the sim robot on one FakeTime."""
    fake = FakeTime()
    for module in (deadline_clock, live_loop, sim_robot):
        monkeypatch.setattr(module, "time", fake)
    return fake


def test_the_schedule_is_absolute_and_skips_overrun_periods(fake_time):
    fake = fake_time
    clock = DeadlineClock(0.01)
    starts = []
    for k in range(200):
        kk, sched, _wake = clock.wait()
        starts.append((kk, sched))
        fake.now += 0.003 if kk != 50 else 0.025  # the work; tick 50 overruns by 1.8 periods
    ks = [k for k, _ in starts]
    # period 51 never starts; 52, already begun when tick 50 ends, starts at once (late)
    assert ks[:51] == list(range(51)) and ks[51] == 52 and ks[52] == 53 and clock.skipped == 1
    # no drift: the 200th start is on the grid, not 200 x (late + work) later
    assert all(abs(s - (100.0 + k * 0.01)) < 1e-9 for k, s in starts)


# -- the loop ------------------------------------------------------------------------------

class ScriptedInput:
    """Samples until `stop_after` [s] from the first poll, then nothing (a tracker gone quiet)."""

    description = "scripted"

    def __init__(self, x, stop_after):
        self.x, self.stop_after, self.start, self.bad, self.last_problem = np.asarray(x), stop_after, None, 0, ""
        self.last = None

    def poll(self, now):
        self.start = self.start or now
        if now - self.start <= self.stop_after:
            self.last = Sample(self.x + [0.0, 0.1 * (now - self.start), 0.0], 0.0, now)
        return self.last

    finished = False

    def close(self):
        pass


class FlakyRobot(SimRobot):
    """A sim robot whose state stops after `lose_after` reads (a lost connection)."""

    description = "flaky"

    def __init__(self, q0, lose_after):
        super().__init__(q0)
        self.reads, self.lose_after, self.sent_after_loss = 0, lose_after, 0

    def read_state(self):
        self.reads += 1
        return super().read_state() if self.reads <= self.lose_after else None

    def send(self, q, gripper):
        self.sent_after_loss += self.reads > self.lose_after
        super().send(q, gripper)


def read_log(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def test_a_stale_input_holds_the_arm_and_says_so(sup, tmp_path, fake_time):
    sup.reset()
    robot = SimRobot(sup.q)
    said = []
    res = run_live(sup, ScriptedInput(sup.ee, stop_after=0.3), robot, seconds=0.9, stale_after=0.1,
                   log=tmp_path / "log.csv", report=said.append)
    rows = read_log(tmp_path / "log.csv")
    assert list(rows[0]) == log_columns(7) + list(LOOP_COLUMNS)
    f = res.figures
    assert res.ended == "time limit" and len(rows) == f.ticks == 90 and f.skipped == f.misses == 0
    stale = [r for r in rows if r["stale"] == "1"]
    # the last sample at 0.3 s, stale 0.1 s later: held from then to the end
    assert stale and all(r["hold"] == "1" for r in stale) and 0.35 < float(stale[0]["t"]) < 0.45
    assert rows[-1]["stale"] == "1"
    q = np.array([[float(r[f"q{i}"]) for i in range(7)] for r in stale])
    assert np.abs(q - q[0]).max() == 0.0  # the same command every held tick
    moving = np.array([[float(r[f"q{i}"]) for i in range(7)] for r in rows if r["stale"] == "0"])
    assert np.abs(np.diff(moving, axis=0)).max() > 1e-4  # it did follow before the input stopped
    assert any("input stale" in m and "holding" in m for m in said)
    assert f.sent == robot.sent == f.ticks and res.limit_violations == 0
    # the log's why says what the loop saw, never "bad sample": a tracker gone quiet ...
    assert all(re.fullmatch(r"no sample for \d+ ms", r["why"]) for r in stale), {r["why"] for r in stale}
    # ... and one that never spoke
    run_live(sup, ScriptedInput(sup.ee, stop_after=-1.0), SimRobot(sup.q), seconds=0.1, stale_after=0.05,
             log=tmp_path / "quiet.csv")
    assert {r["why"] for r in read_log(tmp_path / "quiet.csv")} == {"no sample yet"}


def test_a_lost_robot_stops_the_sending_and_ends_the_session(sup, fake_time):
    sup.reset()
    robot = FlakyRobot(sup.q, lose_after=20)
    said = []
    res = run_live(sup, ScriptedInput(sup.ee, 5.0), robot, seconds=2.0, report=said.append)
    assert res.robot_lost and "no joint state" in res.ended
    assert robot.sent == 20 and robot.sent_after_loss == 0
    assert any("stopped sending" in m for m in said)


class SlowRobot(SimRobot):
    """A sim robot whose send takes 15 ms of the fake clock at ticks 10, 30 and 50: asleep (off
    the CPU, as when the host takes it) or spinning (slow on the CPU, as a slow step would be)."""

    description = "slow"

    def __init__(self, q0, fake, asleep):
        super().__init__(q0)
        self.fake, self.asleep = fake, asleep

    def send(self, q, gripper):
        if self.sent in (10, 30, 50):
            self.fake.work(0.015, on_cpu=not self.asleep)
        super().send(q, gripper)


def test_a_missed_tick_says_whether_the_loop_was_off_its_cpu_or_slow_on_it(sup, fake_time):
    sup.reset()
    slow = SlowRobot(sup.q, fake_time, asleep=True)
    asleep = run_live(sup, ScriptedInput(sup.ee, 5.0), slow, seconds=0.7).figures
    # each 15 ms send missed its deadline; the next tick, its period begun, started late, at once
    assert (asleep.misses, asleep.misses_off_cpu, asleep.misses_late_wake, asleep.skipped) == (3, 3, 0, 0)
    assert "3 with the loop off its CPU" in asleep.miss_causes() and "0 slow on the CPU" in asleep.miss_causes()
    sup.reset()
    busy = run_live(sup, ScriptedInput(sup.ee, 5.0), SlowRobot(sup.q, fake_time, asleep=False), seconds=0.7).figures
    assert (busy.misses, busy.misses_off_cpu, busy.misses_late_wake, busy.skipped) == (3, 0, 0, 0)
    assert "0 with the loop off its CPU" in busy.miss_causes() and "3 slow on the CPU" in busy.miss_causes()
    assert busy.ticks == 70  # back on the grid after each miss


def test_the_deadline_miss_summary_adds_up_to_its_total():
    from afford.live.loop_stats import LoopStats

    stats = LoopStats()
    for miss in (True, True, True, True, False, False):
        stats.add(12_000_000 if miss else 1_000, 0, 0, 0.0, 0.0, miss, False, True)
    stats.why_missed(2_000_000, 0)  # off its CPU
    stats.why_missed(0, 3_000_000)  # woken late
    f = stats.figures(skipped=5)  # and 5 periods the late ticks ran over
    total = int(re.search(r"deadline misses (\d+)", f.line()).group(1))
    causes = f.miss_causes()
    parts = [int(n) for n in re.findall(r"(?:: |, )(\d+) ", causes)]
    assert total == 9 and causes.startswith(" (9 missed: ") and parts == [1, 1, 2, 5] and sum(parts) == total
    from afford.bench.live_timing import _causes  # the bench's line says the same parts

    bench = _causes({"misses": total, "misses_off_cpu": f.misses_off_cpu, "misses_late_wake": f.misses_late_wake,
                     "periods_skipped": f.skipped})
    assert [int(n) for n in re.findall(r"(?:^|, )(\d+) ", bench)] == parts


def test_dry_run_sends_nothing(sup, fake_time):
    sup.reset()
    robot = SimRobot(sup.q)
    res = run_live(sup, ScriptedInput(sup.ee, 5.0), robot, seconds=0.3, dry_run=True)
    assert robot.sent == 0 and res.figures.sent == 0 and res.figures.ticks == 30


def test_replay_input_plays_the_recording_in_real_time(tmp_path):
    p = tmp_path / "rec.csv"
    p.write_text("t,x,y,z,gripper\n0,0.6,0.2,0.1,0\n0.1,0.61,0.2,0.1,0\nbad,row\n0.2,0.62,0.2,0.1,1\n")
    inp = open_input(f"replay:{p}")
    assert inp.bad == 1 and "rec.csv:4" in inp.last_problem
    assert inp.poll(10.0).x[0] == 0.6 and inp.poll(10.05).x[0] == 0.6
    s = inp.poll(10.15)
    assert s.x[0] == 0.61 and abs(s.received - 10.1) < 1e-9 and not inp.finished
    assert inp.poll(10.21).gripper == 1.0 and inp.finished


@pytest.mark.slow  # a subprocess that starts afford (a few seconds on a busy machine)
def test_the_cli_plays_a_replay_on_the_sim_robot_and_logs_it(tmp_path):
    log = tmp_path / "live.csv"
    res = subprocess.run([EXE, "run", KITCHEN, "--input", f"replay:{OPERATOR}", "--robot", "sim",
                          "--seconds", "3.5", "-o", str(log)], capture_output=True, text=True, timeout=120, check=False)
    assert res.returncode == 0, res.stderr
    assert "ended: time limit" in res.stdout and "deadline misses" in res.stdout
    assert "ACTION(lid)" in res.stdout  # the supervisor ran: the grasp funnel was entered
    rows = read_log(log)
    assert 300 <= len(rows) <= 350 and {r["sent"] for r in rows} == {"1"}
    assert abs(float(rows[-1]["t"]) - 3.49) < 1e-9  # on the 10 ms grid to the end
    q = np.array([[float(r[f"q{i}"]) for i in range(7)] for r in rows])
    assert np.isfinite(q).all() and max(float(r["qd_frac"]) for r in rows) <= 1.0 + 1e-6


@pytest.mark.parametrize("args, why", [
    (["--input", "tcp://x"], "unknown input"),
    (["--input", "udp://127.0.0.1"], "expected udp://HOST:PORT"),
    (["--input", "replay:nope.csv"], "nope.csv: cannot read"),
    (["--input", "viewer:http"], "port must be a number"),
    (["--input", f"replay:{OPERATOR}", "--robot", "ur5"], "unknown robot"),
    (["--input", f"replay:{OPERATOR}", "--robot", "rosbridge://127.0.0.1"], "expected rosbridge://HOST:PORT"),
])
def test_bad_inputs_and_robots_exit_2_with_what_would_be_right(args, why, tmp_path):
    res = afford("run", KITCHEN, *args, "-o", str(tmp_path / "l.csv"))
    assert res.returncode == 2 and why in res.stderr and "Traceback" not in res.stderr
    assert not (tmp_path / "l.csv").exists()


@pytest.mark.slow  # a subprocess that starts afford (a few seconds on a busy machine)
def test_an_unreachable_rosbridge_exits_2(tmp_path):
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    res = subprocess.run([EXE, "run", KITCHEN, "--input", f"replay:{OPERATOR}", "--robot",
                          f"rosbridge://127.0.0.1:{port}", "-o", str(tmp_path / "l.csv")],
                         capture_output=True, text=True, timeout=120, check=False)
    assert res.returncode == 2 and "cannot reach rosbridge" in res.stderr, res.stderr


# -- UDP from another process, signals, the log on a kill ----------------------------------

def free_udp_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_run(tmp_path, *args):
    return subprocess.Popen([EXE, "run", KITCHEN, *args, "-o", str(tmp_path / "live.csv")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def wait_for_log(path, rows, timeout=60.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if path.exists() and len(path.read_text().splitlines()) > rows:
            return
        time.sleep(0.1)
    raise AssertionError(f"{path} never had {rows} rows")


@pytest.mark.slow  # a subprocess that starts afford (a few seconds on a busy machine)
def test_udp_hand_stream_from_another_process_drives_the_arm(tmp_path):
    port = free_udp_port()
    run = start_run(tmp_path, "--input", f"udp://127.0.0.1:{port}", "--robot", "sim", "--seconds", "6")
    wait_for_log(tmp_path / "live.csv", 20)  # the loop is up (holding: no sample yet)
    junk = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    junk.sendto(b'{"t": 0, "x": "left"}', ("127.0.0.1", port))
    sender = subprocess.run([EXE, "send", "--to", f"udp://127.0.0.1:{port}",
                             "--replay", OPERATOR, "--seconds", "2.5"], capture_output=True, text=True, timeout=60, check=False)
    assert sender.returncode == 0 and "sent 7" in sender.stdout  # 76 samples at 30 Hz
    _out, err = run.communicate(timeout=60)
    assert run.returncode == 0, err
    rows = read_log(tmp_path / "live.csv")
    live = [r for r in rows if r["stale"] == "0"]
    assert 200 <= len(live) <= 300  # 2.5 s of samples (+ stale_after) drove the arm
    sent = np.loadtxt(OPERATOR, delimiter=",", skiprows=1)[:76, 1:4]
    ref = np.array([[float(r[f"ref_{a}"]) for a in "xyz"] for r in live])
    # every reference the loop used is one of the sender's samples (to the log's 6 decimals)
    assert np.abs(ref[:, None, :] - sent[None]).max(axis=2).min(axis=1).max() < 2e-6
    assert "refused (last: keys do not make" in err  # the junk datagram, reported
    assert "input stale" in err  # before the first sample and after the sender stopped
    tail = [r for r in rows if float(r["t"]) > float(live[-1]["t"]) + 0.3]
    assert tail and {r["hold"] for r in tail} == {"1"}


@pytest.mark.slow
@pytest.mark.parametrize("sig, ended", [(signal.SIGTERM, "SIGTERM"), (signal.SIGINT, "SIGINT")])
def test_sigterm_and_ctrl_c_end_the_session_cleanly(tmp_path, sig, ended):
    run = start_run(tmp_path, "--input", f"udp://127.0.0.1:{free_udp_port()}", "--robot", "sim")
    wait_for_log(tmp_path / "live.csv", 50)
    run.send_signal(sig)
    out, err = run.communicate(timeout=30)
    assert run.returncode == 0, err
    assert f"ended: {ended}" in out and "Traceback" not in err
    assert len(read_log(tmp_path / "live.csv")) >= 50


@pytest.mark.slow  # a subprocess that starts afford (a few seconds on a busy machine)
def test_a_killed_session_loses_at_most_the_last_tenth_of_a_second_of_its_log(tmp_path):
    run = start_run(tmp_path, "--input", f"replay:{OPERATOR}", "--robot", "sim")
    wait_for_log(tmp_path / "live.csv", 1)
    time.sleep(3.0)
    run.send_signal(signal.SIGKILL)
    run.communicate(timeout=30)
    rows = read_log(tmp_path / "live.csv")
    last_wall = float(rows[-1]["wall"])
    assert time.time() - last_wall < 0.1 + 0.5 + 0.5  # flushed every 0.1 s (+ the kill's delay)
    assert len(rows) >= 150


# -- the robot's messages and the 3D mouse, without their hardware ---------------------------

def test_joint_states_from_the_robot_are_checked_before_use():
    from afford.live.rosbridge_link import arm_positions as _arm_positions

    names = tuple(f"left_{j}" for j in ("s0", "s1", "e0", "e1", "w0", "w1", "w2"))
    cache = {}
    msg = {"name": ["head_pan", *reversed(names)], "position": [9.0, *range(7)]}
    assert list(_arm_positions(msg, names, cache)) == [6, 5, 4, 3, 2, 1, 0]  # by name, not by place
    for bad in ({"name": list(names), "position": [0.0] * 6},  # lengths differ
                {"name": list(names), "position": [0.0] * 6 + [float("nan")]},
                {"name": list(names), "position": [0.0] * 6 + [True]},
                {"name": list(names[:6]), "position": [0.0] * 6},  # the arm's w2 missing
                {"name": [f"j{i}" for i in range(100)], "position": [0.0] * 100},
                [1, 2], None):
        assert _arm_positions(bad, names, cache) is None


def test_the_shared_block_gives_the_newest_whole_state_and_never_a_half_written_one():
    from afford.live.link_block import SEQ, new_block, open_block

    mine, fd = new_block(7)
    theirs = open_block(fd, 7)  # the link process's view: the same memory
    assert mine.read_state() is None  # nothing written yet
    for k in range(3):
        theirs.write_state(np.arange(7.0) + k, 10.0 + k)
    seq, received, q = mine.read_state()
    assert (seq, received, list(q)) == (6.0, 12.0, [2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0])
    theirs.f[SEQ] += 1.0  # the writer is half-way through a state: the reader does not use it
    assert mine.read_state() is None
    theirs.f[SEQ] += 1.0
    assert mine.read_state()[0] == 8.0
    theirs.count_bad()
    assert mine.bad == 1 and mine.lost == ""
    theirs.set_lost("the rosbridge connection closed (\u00e9 " + "x" * 5000 + ")")
    theirs.set_lost("a later reason")  # the first reason is the one kept
    assert mine.lost.startswith("the rosbridge connection closed (\u00e9 x") and len(mine.lost.encode()) <= 1024


def test_the_link_sends_only_the_newest_of_queued_commands_and_stops_at_close():
    import os

    from afford.live.link_block import COMMAND, close_frame, command_frame
    from afford.live.rosbridge_link import serve

    FRAME, CLOSE_FRAME = command_frame(7), close_frame(7)

    class Sent:
        def __init__(self):
            self.got = []

        def send(self, q, gripper):
            self.got.append((list(q), gripper))

    r, w = os.pipe()
    frames = [FRAME.pack(COMMAND, *([float(k)] * 7), k / 10) for k in range(5)]
    os.write(w, b"".join(frames[:3]))  # three queued while the link was held up: one goes out
    blob = frames[3] + frames[4] + CLOSE_FRAME + frames[0]  # after close nothing more is read
    link = Sent()
    os.write(w, blob[:40])  # a frame split across reads is put back together
    pid = os.fork()
    if pid == 0:  # the writer's second half comes once the link has read the first
        end = time.monotonic() + 60
        while unread(w) and time.monotonic() < end:
            time.sleep(0.005)
        os.write(w, blob[40:])
        os._exit(0)
    serve(link, r, FRAME)
    os.waitpid(pid, 0)
    assert [g for _q, g in link.got] == [0.2, 0.4]  # the newest of each read
    assert link.got[-1][0] == [4.0] * 7
    os.close(w)
    serve(Sent(), r, FRAME)  # the writer gone (its end closed): serve returns
    os.close(r)


def unread(fd):
    """Bytes waiting in the pipe of `fd` (either end)."""
    import fcntl
    import struct
    import termios

    return struct.unpack("i", fcntl.ioctl(fd, termios.FIONREAD, b"\0" * 4))[0]


class FakeMouse:
    def __init__(self):
        self.x = self.y = self.z = 0.0
        self.buttons = [0, 0]

    def read(self):
        return self

    def close(self):
        pass


def test_the_3d_mouse_integrates_deflection_within_reach_and_toggles_the_gripper():
    from afford.live.spacemouse_input import REACH, SPEED, SpaceMouseInput

    dev = FakeMouse()
    m = SpaceMouseInput(start=np.array([0.6, 0.2, 0.1]), open_device=lambda: dev)
    m.close()  # drive it by hand below, not from its thread
    dev.x, dev.z = 1.0, 0.02  # z inside the dead band
    m.advance(dev, 0.08, 1.0)
    s = m.poll(1.0)
    assert np.allclose(s.x, [0.6 + SPEED * 0.08, 0.2, 0.1]) and s.gripper == 0.0
    m.advance(dev, 5.0, 1.5)  # a stalled read moves it by 0.1 s at most, not by the stall
    assert m.poll(0).x[0] == pytest.approx(0.6 + SPEED * 0.18)
    for k in range(100):
        m.advance(dev, 0.1, 2.0 + k)
    assert m.poll(0).x[0] == pytest.approx(0.6 + REACH)  # kept within reach of the start
    dev.buttons = [1, 0]
    m.advance(dev, 0.01, 200.0)
    m.advance(dev, 0.01, 201.0)  # held down: one toggle only
    assert m.poll(0).gripper == 1.0
    dev.x = float("nan")
    m.advance(dev, 0.01, 202.0)
    assert m.bad == 1 and np.isfinite(m.poll(0).x).all()


def test_a_skeleton_replay_gives_the_operator_hand():
    sk, op = open_input(f"replay:{SKELETON}"), open_input(f"replay:{OPERATOR}")
    for now in (0.0, 1.0, 2.5, 7.0):
        a, b = sk.poll(100.0 + now), op.poll(100.0 + now)
        assert np.abs(a.x - b.x).max() < 1e-4 and a.gripper == b.gripper


def test_a_rewound_replay_plays_again_from_its_first_row(tmp_path):
    p = tmp_path / "rec.csv"
    p.write_text("t,x,y,z,gripper\n0,0.6,0.2,0.1,0\n0.1,0.61,0.2,0.1,1\n")
    inp = open_input(f"replay:{p}")
    assert inp.poll(5.0).x[0] == 0.6 and inp.poll(5.2).x[0] == 0.61 and inp.finished
    inp.rewind()
    assert not inp.finished
    s = inp.poll(9.0)
    assert s.x[0] == 0.6 and s.received == 9.0 and inp.poll(9.15).gripper == 1.0 and inp.finished


@pytest.mark.slow  # a few seconds of real-time loop in a subprocess
def test_the_bench_runs_the_live_loop_for_the_seconds_asked_and_says_what_the_host_took():
    res = subprocess.run([EXE, "bench", "--quick", "--only", "live", "--live-seconds", "2", "--json"],
                         capture_output=True, text=True, timeout=300, check=False)
    assert res.returncode == 0, res.stderr
    live = json.loads(res.stdout)["live"]
    sim = live["sim"]
    assert sim["ticks"] == 200 and 0 <= sim["misses"] <= sim["ticks"]
    assert sim["tick_p50_us"] <= sim["tick_p99_us"] <= sim["tick_max_us"]
    hot = live["back_to_back"]  # the whole loop without sleeping, as the offline tick is timed
    assert hot["ticks"] == 300 and 0 < hot["own_p50_us"] <= hot["work_p50_us"]
    if Path("/proc/stat").exists():
        assert sim["host_steal_ms"] >= 0.0
    bad = subprocess.run([EXE, "bench", "--only", "live", "--live-seconds", "0"], capture_output=True, text=True,
                         timeout=60, check=False)
    assert bad.returncode == 2 and "--live-seconds" in bad.stderr and "Traceback" not in bad.stderr
