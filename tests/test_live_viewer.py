"""`afford run --input viewer`: the viser hand target with a real browser (Debian's chromium).

The browser's connection is what makes the target a live input (no browser: the arm holds).
Dragging the gizmo is viser's own; here the target is moved on the server side, as a drag
updates it, and the gripper button's handler is called as a click calls it.
"""

import shutil
import socket
import subprocess
import time

import numpy as np
import pytest

from afford.live.live_loop import run_live
from afford.live.sim_robot import SimRobot
from afford.runtime.supervisor import Supervisor

pytestmark = pytest.mark.slow
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def _port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.skipif(CHROMIUM is None, reason="no chromium (Debian's package) to open the viewer with")
def test_the_viewer_hand_drives_the_arm_while_a_browser_is_connected(tmp_path):
    pytest.importorskip("viser", reason="viser is not installed")
    from afford.live.viewer_input import ViewerInput

    sup = Supervisor("scenes/kitchen.yaml")
    inp = ViewerInput(sup, scene="scenes/kitchen.yaml", port=_port())
    browser = None
    try:
        assert inp.poll(0.0) is None  # no browser yet: no sample, the loop would hold
        browser = subprocess.Popen([CHROMIUM, "--headless=new", "--no-sandbox", "--use-angle=swiftshader",
                                    f"--user-data-dir={tmp_path / 'profile'}", inp.url],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        assert inp.viewer.wait_for_browser(90.0), "chromium never connected to the viewer"
        target = sup.ee + np.array([0.0, 0.05, 0.03])
        inp.viewer.command("hand", tuple(target))  # as a drag of the gizmo sets it
        inp.viewer.command("click")  # as a click on the button
        time.sleep(0.2)
        res = run_live(sup, inp, SimRobot(sup.q), seconds=1.5, on_tick=inp.viewer.publish)
        assert res.figures.stale_ticks == 0 and res.ended == "time limit"
        assert np.linalg.norm(sup.ee - target) < 0.005  # the arm went to the target
        assert inp.poll(0.0).gripper == 1.0
        end = time.monotonic() + 30  # the page shows the run: the loop's ticks are drawn
        while time.monotonic() < end and inp.viewer.drawn == 0:
            time.sleep(0.1)
        assert inp.viewer.drawn > 0 and inp.viewer.shown_state in sup.spec.by_name
        browser.terminate()
        browser.wait(timeout=30)
        end = time.monotonic() + 30
        while time.monotonic() < end and (inp.viewer.hand() or (0, 0, 1))[2]:
            time.sleep(0.1)
        res = run_live(sup, inp, SimRobot(sup.q), seconds=0.6, stale_after=0.2)
        assert res.figures.stale_ticks > 0  # the browser is gone: the samples age, the arm holds
    finally:
        if browser is not None and browser.poll() is None:
            browser.kill()
        inp.close()
