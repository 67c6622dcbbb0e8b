"""Bench section "live": the 100 Hz loop of `afford run`, beside the offline tick.

- offline: the supervisor's tick on the kitchen recording, back to back (no schedule);
- sim: the live loop (real time, absolute deadlines, SCHED_FIFO where allowed) from a
  replay of the recording to the kinematic robot;
- rosbridge: the same to the rospy Baxter arm of tests/ through a real ROS master and
  rosbridge (../shared/ros), skipped with the reason when they cannot start;
- viewer: the sim loop with `--view`'s viewer (afford.viewer.live: Baxter, objects,
  fixtures, panel) and a headless chromium connected;
- flood: the sim loop from a UDP input that a tracker drives at 30 Hz while 2500 hostile
  4 KB datagrams a second arrive from another source, then from the tracker's own address
  (udp_flood, in a process of its own, its datagrams the costliest to parse and the
  costliest the input's cheap checks let through): the tick's p99 under a flood.

Figures: deadline misses per 10 000 ticks, tick p50/p99/max (wake -> command sent), and
the loop's own work per tick (tick minus the supervisor's step) as a share of the offline
tick, both as it runs (after each 10 ms sleep, caches cold) and with the whole loop run
back to back (BackToBack: no sleep, caches warm, as the offline tick is timed). Targets: no
deadline miss at 100 Hz with sim and rosbridge; own work <= 20 %.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np

from afford.bench.headless_chromium import HeadlessChromium
from afford.live.deadline_clock import DeadlineClock
from afford.live.live_loop import LiveResult, run_live
from afford.live.realtime import make_ordinary, make_realtime
from afford.live.replay_input import ReplayInput
from afford.live.sim_robot import SimRobot
from afford.live.udp_input import UdpInput
from afford.robots import DEFAULT_ROBOT
from afford.runtime.supervisor import Supervisor
from afford.sim.operator_csv import read_operator, resample

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "scenes" / "kitchen.yaml"
OPERATOR = ROOT / "scenes" / "recordings" / "kitchen_operator.csv"
ROBOT_NODE = ROOT / "tests" / f"ros_fake_{DEFAULT_ROBOT}.py"  # the rospy node that plays the default robot
SHARED = Path(os.environ.get("AFFORD_SHARED_DIR", ROOT.parent / "shared"))


class LoopedReplay:
    """The recording again and again (it starts and ends at the same rest pose), read once:
    re-reading the file at each loop, inside a tick, missed that tick's deadline."""

    description = "replay (looped)"

    def __init__(self) -> None:
        self._r = ReplayInput(OPERATOR)
        self.bad, self.last_problem = 0, ""

    def poll(self, now: float) -> Any:
        if self._r.finished:
            self._r.rewind()
        return self._r.poll(now)

    finished = False

    def close(self) -> None:
        pass


def _offline(quick: bool) -> dict:
    sup = Supervisor(SCENE)
    st = resample(read_operator(OPERATOR))
    ts = []
    for _ in range(1 if quick else 3):
        sup.reset()
        for k in range(len(st.t)):
            t0 = time.perf_counter_ns()
            sup.step(float(st.t[k]), st.x[k], float(st.gripper[k]))
            ts.append(time.perf_counter_ns() - t0)
    a = np.asarray(ts) / 1e3
    return {"p50": round(float(np.percentile(a, 50)), 1), "p99": round(float(np.percentile(a, 99)), 1)}


class BackToBack(DeadlineClock):
    """A schedule that never sleeps: each tick starts as the last ends, so the loop runs as
    the offline tick is timed (caches warm), and its own work can be set beside it."""

    def wait(self) -> tuple[int, float, float]:
        self.k += 1
        now = time.monotonic()
        return self.k, now, now


def _own_back_to_back(ticks: int) -> dict:
    """The whole loop (sim robot, looped replay, the kitchen's supervisor) run back to back."""
    sup = Supervisor(SCENE)
    out = run_live(sup, LoopedReplay(), SimRobot(sup.q), seconds=ticks * sup.dt, clock=BackToBack(sup.dt))
    f = _figures(out)
    return {k: f[k] for k in ("ticks", "own_p50_us", "own_p99_us", "work_p50_us", "work_p99_us", "step_p50_us")}


def host_steal_ms() -> float | None:
    """CPU time the host took from this virtual machine so far [ms, summed over its CPUs]
    (/proc/stat's steal; None where there is none to read): a deadline missed while the
    host held the CPU is the machine's, not the loop's."""
    try:
        with open("/proc/stat") as f:
            fields = f.readline().split()
        return 1e3 * int(fields[8]) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return None


def _looped(run: Callable[[], LiveResult]) -> dict:
    """run() -> LiveResult, with the host's steal over it beside the loop's figures."""
    before = host_steal_ms()
    out = run()
    after = host_steal_ms()
    fig = _figures(out)
    if before is not None and after is not None:
        fig["host_steal_ms"] = round(after - before, 1)
    if out.robot_lost:
        fig["ended"] = out.ended
    return fig


def _causes(f: dict) -> str:
    """Why the deadlines were missed, in parts that add up to `misses` (LoopStats.miss_causes)."""
    skipped = f.get("periods_skipped", 0)
    slow = f["misses"] - f["misses_off_cpu"] - f["misses_late_wake"] - skipped
    return (f"{f['misses_off_cpu']} with the loop off its CPU > 1 ms in the tick, {f['misses_late_wake']} woken "
            f"> 1 ms late, {slow} slow on the CPU, {skipped} periods skipped")


def _figures(res: Any) -> dict:
    f = res.figures
    return {"ticks": f.ticks + f.skipped, "misses": f.misses + f.skipped, "periods_skipped": f.skipped,
            "misses_per_10k": round(f.misses_per_10k(), 2), "tick_p50_us": round(f.tick_p50_us, 1),
            "tick_p99_us": round(f.tick_p99_us, 1), "tick_max_us": round(f.tick_max_us, 1),
            "own_p50_us": round(f.own_p50_us, 1), "own_p99_us": round(f.own_p99_us, 1),
            "work_p50_us": round(f.work_p50_us, 1), "work_p99_us": round(f.work_p99_us, 1),
            "step_p50_us": round(f.step_p50_us, 1), "misses_off_cpu": f.misses_off_cpu,
            "misses_late_wake": f.misses_late_wake, "stale_ticks": f.stale_ticks}


def _sim(seconds: float, view: bool = False) -> dict:
    sup = Supervisor(SCENE)
    on_tick, closers = None, []
    if view:
        from afford.viewer.live import LiveView

        shown = LiveView(sup, scene=SCENE, port=_free_port())
        closers.append(shown.close)
        browser = HeadlessChromium.start(shown.url)
        if browser is None:
            shown.close()
            return {"skipped": "no chromium to connect to the viewer"}
        closers.insert(0, browser.stop)
        if not shown.wait_for_browser(90.0):
            for c in closers:
                c()
            return {"skipped": "chromium did not connect to the viewer within 90 s"}
        on_tick = shown.publish
    try:
        return _looped(lambda: run_live(sup, LoopedReplay(), SimRobot(sup.q), seconds=seconds, on_tick=on_tick))
    finally:
        for c in closers:
            c()


FLOOD_RATE = 2500  # hostile datagrams a second


def _flood(seconds: float, from_tracker: bool) -> dict:
    """The sim loop from a UDP input under a flood (udp_flood) for `seconds`."""
    sup = Supervisor(SCENE)
    inp = UdpInput("127.0.0.1", 0)
    code = (f"from afford.bench.udp_flood import flood; "
            f"flood({inp.port}, {seconds + 5.0}, {FLOOD_RATE}, from_tracker={from_tracker})")
    sender = subprocess.Popen(_ordinary([sys.executable, "-c", code]), stdout=subprocess.PIPE, text=True)
    try:
        end = time.monotonic() + 30.0  # the sender's start (its interpreter and imports)
        while inp.poll(time.monotonic()) is None and time.monotonic() < end:
            time.sleep(0.01)
        if inp.received == 0:
            return {"skipped": "the flood's tracker sent nothing within 30 s"}
        bad0, taken0 = inp.bad, inp.received
        fig = _looped(lambda: run_live(sup, inp, SimRobot(sup.q), seconds=seconds))
        fig["refused"], fig["taken"] = inp.bad - bad0, inp.received - taken0
        out = sender.communicate(timeout=seconds + 60.0)[0].split()
        if len(out) == 3:
            fig["flood_per_s"] = round(int(out[1]) / float(out[2]))
        return fig
    finally:
        if sender.poll() is None:
            sender.kill()
            sender.wait(timeout=10)
        inp.close()


def _ordinary(cmd: list[str]) -> list[str]:
    """A child of this (SCHED_FIFO) process would inherit it: start it at ordinary scheduling."""
    return ["chrt", "-o", "0", *cmd] if shutil.which("chrt") else cmd


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _rosbridge(seconds: float) -> dict:
    script = SHARED / "ros" / "rosbridge"
    if not script.exists():
        return {"skipped": f"no {script} (../shared/ros beside the repository)"}
    if not ROBOT_NODE.exists():
        return {"skipped": f"no {ROBOT_NODE} (the robot node; run the bench from a source checkout)"}
    d = Path(tempfile.mkdtemp(prefix="afford-bench-ros-"))
    port = _free_port()
    res = subprocess.run(_ordinary([str(script), "start", str(d), str(port)]), capture_output=True, text=True,
                         timeout=900, check=False)
    if res.returncode != 0:
        return {"skipped": f"the ROS master and rosbridge did not start: {res.stderr.strip()[-200:]}"}
    node = None
    try:
        chrt = "chrt -f 5" if shutil.which("chrt") and os.geteuid() == 0 else ""
        if chrt:  # the robot's side has its own computer in real life
            subprocess.run(["chrt", "-a", "-f", "-p", "5", (d / "rosbridge.pid").read_text().strip()],
                           capture_output=True, timeout=10, check=False)
        sup = Supervisor(SCENE)
        (d / "robot").mkdir()
        q0 = " ".join(f"{v:.6f}" for v in sup.q)
        cmd = f"source {d}/env.sh && exec {chrt} /usr/bin/python3 {ROBOT_NODE} --q0 {q0} --out {d}/robot"
        node = subprocess.Popen(_ordinary(["bash", "-c", cmd]), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        from afford.errors import InputError
        from afford.live.rosbridge_robot import RosbridgeRobot

        robot = None
        for _ in range(10):  # the node needs a moment to register and publish
            try:
                robot = RosbridgeRobot("127.0.0.1", port, "left", speed_ratio=1.0)
                break
            except InputError:
                time.sleep(1.0)
        if robot is None:
            return {"skipped": "the robot node's joint states never reached rosbridge"}
        st = robot.read_state()
        sup = Supervisor(SCENE, q0=st.q if st is not None else None)
        return _looped(lambda: run_live(sup, LoopedReplay(), robot, seconds=seconds))
    finally:
        if node is not None:
            node.terminate()
            node.wait(timeout=10)
        subprocess.run([str(script), "stop", str(d)], capture_output=True, timeout=60, check=False)


def run(quick: bool = False, seconds: float | None = None) -> dict:
    """The offline tick, then the live loop for 3 s (quick) or `seconds` (30) with sim and
    rosbridge, half as long with the viewer."""
    seconds = (3.0 if quick else 30.0) if seconds is None else float(seconds)
    offline = _offline(quick)
    own_hot = _own_back_to_back(300 if quick else 3000)
    got = make_realtime()
    try:
        sim = _sim(seconds)
        flood = {"from another source": _flood(seconds / 3, from_tracker=False),
                 "from the tracker's address": _flood(seconds / 3, from_tracker=True)}
        if quick:
            ros = {"skipped": "--quick: rosbridge is measured by the full bench"}
            view = {"skipped": "--quick: the viewer is measured by the full bench"}
        else:
            ros = _rosbridge(seconds)
            view = _sim(seconds / 2, view=True)
    finally:
        make_ordinary()
    share = work_share = work_of_step = None
    if "own_p50_us" in sim and offline["p50"]:
        share = round(100.0 * sim["own_p50_us"] / offline["p50"], 1)
        work_share = round(100.0 * sim["work_p50_us"] / offline["p50"], 1)
        work_of_step = round(100.0 * sim["work_p50_us"] / max(sim["step_p50_us"], 1e-9), 1)
    return {"live": {"offline_tick_us": offline, "scheduling": got, "sim": sim, "rosbridge": ros,
                     "viewer": view, "udp_flood": flood, "own_share_pct": share, "work_share_pct": work_share,
                     "work_of_loop_step_pct": work_of_step, "back_to_back": own_hot,
                     "own_back_to_back_us": own_hot["own_p50_us"],
                     "own_back_to_back_share_pct": round(100.0 * own_hot["own_p50_us"] / offline["p50"], 1),
                     "work_back_to_back_share_pct": round(100.0 * own_hot["work_p50_us"] / offline["p50"], 1)}}


def table(result: dict) -> list[tuple[str, str]]:
    live = result.get("live")
    if not live:
        return []
    o = live["offline_tick_us"]
    rows = [("live: offline tick (back to back)", f"p50 {o['p50']:.1f} µs, p99 {o['p99']:.1f} µs"),
            ("live: scheduling", live["scheduling"])]
    for name in ("sim", "rosbridge", "viewer"):
        f = live[name]
        if "skipped" in f:
            rows.append((f"live loop, {name}", f"skipped: {f['skipped']}"))
            continue
        rows.append((f"live loop, {name}",
                     f"{f['misses_per_10k']:.1f} deadline misses / 10 000 ticks ({f['misses']} in {f['ticks']}"
                     + (f": {_causes(f)}" if f["misses"] else "") + "), "
                     f"tick p50 {f['tick_p50_us']:.0f} µs p99 {f['tick_p99_us']:.0f} µs max {f['tick_max_us']:.0f} µs; "
                     f"own work p50 {f['own_p50_us']:.0f} µs p99 {f['own_p99_us']:.0f} µs before the command, "
                     f"{f['work_p50_us']:.0f} µs in all; step p50 {f['step_p50_us']:.0f} µs"
                     + (f"; the host took {f['host_steal_ms']:.0f} ms of CPU meanwhile (steal)"
                        if "host_steal_ms" in f else "")
                     + (f"; {f['ended']}" if "ended" in f else "")))
    for name, f in live.get("udp_flood", {}).items():
        label = f"live loop, sim from udp under a flood {name}"
        if "skipped" in f:
            rows.append((label, f"skipped: {f['skipped']}"))
            continue
        rows.append((label, f"tick p50 {f['tick_p50_us']:.0f} µs p99 {f['tick_p99_us']:.0f} µs max "
                            f"{f['tick_max_us']:.0f} µs; {f['misses']} deadline misses in {f['ticks']} ticks"
                            + (f" ({_causes(f)})" if f["misses"] else "") + "; "
                            f"{f.get('flood_per_s', '?')} hostile 4 KB datagrams a second sent, {f['refused']} "
                            f"refused; {f['taken']} tracker samples taken, {f['stale_ticks']} ticks stale"))
    if live["own_share_pct"] is not None:
        rows.append(("live: loop's own work as it runs / offline tick (sim, p50)",
                     f"{live['own_share_pct']:.0f} % before the command, {live['work_share_pct']:.0f} % in all "
                     "(cold after each sleep, as the step in the loop is)"))
        rows.append(("live: loop's own work / the step in the loop",
                     f"{live['work_of_loop_step_pct']:.0f} % in all (both after the same sleep, caches alike)"))
    b = live["back_to_back"]
    rows.append(("live: the loop run back to back (no sleep: caches warm, as the offline tick)",
                 f"own work p50 {b['own_p50_us']:.1f} µs before the command "
                 f"({live['own_back_to_back_share_pct']:.0f} % of the offline tick), {b['work_p50_us']:.1f} µs in all "
                 f"({live['work_back_to_back_share_pct']:.0f} %; target <= 20 %); the step in it p50 {b['step_p50_us']:.0f} µs"))
    return rows
