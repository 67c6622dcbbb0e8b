"""The real ROS 1 master and rosbridge of ../shared/ros for the live tests, and a robot node on them.

The machinery needs Debian's ROS 1 packages (the shared script installs them as root with
apt-get) and the message manifests rosbridge loads types by (libstd-msgs-dev,
libsensor-msgs-dev, libtrajectory-msgs-dev; `make test-slow` installs them). Where any of
that cannot be had, the tests skip and say which. A test module makes `running_bridge` its
fixture: `bridge = pytest.fixture(scope="module")(running_bridge)`.
"""

from __future__ import annotations

import csv
import os
import random
import shutil
import signal
import socket
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SHARED = Path(os.environ.get("AFFORD_SHARED_DIR", ROOT.parent / "shared"))  # CI: ../shared
SCRIPT = SHARED / "ros" / "rosbridge"
MANIFESTS = ("/usr/share/std_msgs/package.xml", "/usr/share/sensor_msgs/package.xml")
TRAJECTORY_MANIFEST = "/usr/share/trajectory_msgs/package.xml"


def why_not() -> str:
    """Why the machinery cannot run here ("" if it can)."""
    if not SCRIPT.exists():
        return f"no {SCRIPT} (the repository's ../shared/ros, laid beside it in CI)"
    have_ros = shutil.which("roscore") is not None
    if not have_ros and (os.geteuid() != 0 or shutil.which("apt-get") is None):
        return "ROS 1 is not installed and cannot be (needs root and apt-get)"
    if not all(Path(m).exists() for m in MANIFESTS):
        return ("rosbridge cannot load std_msgs and sensor_msgs without their package.xml: install "
                "libstd-msgs-dev libsensor-msgs-dev (`make test-slow` does, as root)")
    return ""


def why_no_trajectory() -> str:
    """Why trajectory_msgs cannot be used here ("" if it can): rosbridge needs its package.xml,
    the robot node its Python module."""
    probe = subprocess.run(["/usr/bin/python3", "-c", "import trajectory_msgs.msg"], capture_output=True, check=False)
    if not Path(TRAJECTORY_MANIFEST).exists() or probe.returncode != 0:
        return ("no trajectory_msgs for rosbridge and rospy: install libtrajectory-msgs-dev "
                "python3-trajectory-msgs (`make test-slow` does, as root)")
    return ""


def free_port() -> int:
    for _ in range(50):
        p = random.randrange(20000, 40000)
        try:
            for q in (p, p + 2000):  # rosbridge and its master
                with socket.socket() as s:
                    s.bind(("127.0.0.1", q))
            return p
        except OSError:
            continue
    raise RuntimeError("no free port pair")


def running_bridge(tmp_path_factory) -> Iterator[dict]:
    """A master and rosbridge for the tests of a module: {"dir", "port", "url"}."""
    why = why_not()
    if why:
        pytest.skip(why)
    d = tmp_path_factory.mktemp("ros")
    port = free_port()
    res = subprocess.run([str(SCRIPT), "start", str(d), str(port)], capture_output=True, text=True, timeout=900, check=False)
    if res.returncode != 0:
        subprocess.run([str(SCRIPT), "stop", str(d)], capture_output=True, timeout=60, check=False)
        pytest.skip(f"the ROS master and rosbridge did not start: {res.stderr.strip()[-300:]}")
    # The robot's side runs on its own computer in real life; on this shared machine it gets a
    # real-time priority where allowed, so that the test sees afford's timing, not starvation.
    for name in ("rosbridge", "roscore"):
        realtime_pid((d / f"{name}.pid").read_text().strip())
    yield {"dir": d, "port": port, "url": f"rosbridge://127.0.0.1:{port}"}
    subprocess.run([str(SCRIPT), "stop", str(d)], capture_output=True, timeout=60, check=False)


def robot_node(bridge: dict, node: Path, args: str, out: Path, log: Path) -> subprocess.Popen:
    """A rospy node (`node` with `args`) under Debian's python3 on `bridge`, once it has
    published 20 joint states (its OUT/states.csv); stop it with `stop_node`."""
    cmd = f"source {bridge['dir']}/env.sh && exec {realtime_prefix()} /usr/bin/python3 {node} {args} --out {out}"
    with log.open("w") as f:  # the child keeps its own copy of the descriptor
        proc = subprocess.Popen(["bash", "-c", cmd], stdout=subprocess.DEVNULL, stderr=f)
    end = time.monotonic() + 30
    while time.monotonic() < end and len(lines(out / "states.csv")) < 20:
        time.sleep(0.1)
    if len(lines(out / "states.csv")) < 20:
        proc.kill()
        pytest.fail(f"the robot node {node.name} did not publish: " + log.read_text()[-500:])
    return proc


def stop_node(proc: subprocess.Popen) -> None:
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()


def may_chrt() -> bool:
    return shutil.which("chrt") is not None and os.geteuid() == 0


def realtime_pid(pid: str) -> None:
    """SCHED_FIFO 5 for every thread of a running process, where allowed."""
    if may_chrt():
        subprocess.run(["chrt", "-a", "-f", "-p", "5", pid], capture_output=True, timeout=10, check=False)


def realtime_prefix() -> str:
    return "chrt -f 5" if may_chrt() else ""


def lines(p: Path) -> list[str]:
    return p.read_text().splitlines() if p.exists() else []


def table(p: Path) -> list[dict]:
    with p.open() as f:
        return list(csv.DictReader(f))
