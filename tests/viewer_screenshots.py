"""Make the README's viewer screenshots (docs/img/viewer_replay.png, viewer_live.png).

    .venv/bin/python tests/viewer_screenshots.py [replay|live]     # both by default

Replay: `afford view` on the kitchen log (classifier intentions) opened at t = 2.5 s, in
ACTION(lid). Live: a Supervisor stepping an `afford operator` recording of the workshop
("grasp key; unlock lock; release") at 100 Hz with a LiveView, paused 1 s after the lock
opened: FREE_MOTION lit (the key let go), the lock open because "unlock done". Both are
taken in headless Debian Chromium (1280 x 800); the recordings are deterministic, so the
pictures change only when the viewer does.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
KITCHEN = str(ROOT / "scenes/kitchen.yaml")
OPERATOR = str(ROOT / "scenes/recordings/kitchen_operator.csv")
WORKSHOP = str(ROOT / "scenes/workshop.afford")


def shoot(url: str, out: Path, settle: float = 40.0) -> None:
    """`afford screenshot` of the page (software WebGL's first frames are slow: a long wait)."""
    from afford.viewer.page_shot import shoot as page_shot

    shot = page_shot(url, out, wait=settle)
    print(f"wrote {out}: t = {shot.time} s, state {shot.state}")


def replay(out: Path) -> None:
    log = Path(tempfile.mkdtemp()) / "kitchen.csv"
    subprocess.run([sys.executable, "-m", "afford", "simulate", KITCHEN, "--operator", OPERATOR,
                    "--intent", "classifier", "-q", "-o", str(log)], check=True)
    proc = subprocess.Popen([sys.executable, "-m", "afford", "view", KITCHEN, "--log", str(log),
                             "--time", "2.5", "--port", "8301"], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout is not None
        url = None
        while url is None:
            m = re.search(r"viewer at (\S+)", proc.stdout.readline())
            url = m.group(1) if m else None
        shoot(url, out)
    finally:
        proc.terminate()


def live(out: Path) -> None:
    import afford
    from afford.sim.operator_csv import read_operator
    from afford.viewer import LiveView

    rec_file = Path(tempfile.mkdtemp()) / "workshop_operator.csv"
    subprocess.run([sys.executable, "-m", "afford", "operator", WORKSHOP, "--task",
                    "grasp key; unlock lock; release", "-o", str(rec_file)], check=True)
    sup = afford.Supervisor(WORKSHOP)
    view = LiveView(sup, scene=WORKSHOP, port=8302)
    rec = read_operator(rec_file)
    try:
        for k in range(len(rec.t)):
            r = sup.step(float(rec.t[k]), rec.x[k], float(rec.gripper[k]))
            view.publish(r, float(rec.t[k]), float(rec.gripper[k]))
            if sup.object_states.get("lock") == "open" and sup.world.changes[-1][0] < rec.t[k] - 1.0:
                break
            time.sleep(0.01)
        shoot(view.url, out)
    finally:
        view.close()


if __name__ == "__main__":
    img = ROOT / "docs/img"
    which = sys.argv[1:] or ["replay", "live"]
    if "replay" in which:
        replay(img / "viewer_replay.png")
    if "live" in which:
        live(img / "viewer_live.png")
