"""A 30-state machine on the viewer, in Chromium: the panel shows the current state and its
neighbours, the whole machine opens with a click; the exported page keeps one clock; and
`afford screenshot` shoots a live and an exported page (Debian's chromium, slow)."""

from __future__ import annotations

import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from afford.cli import cli
from afford.cli.common import run_guarded
from afford.runtime.load import load_spec
from afford.viewer.log_track import read_log

pytestmark = pytest.mark.slow
WORKBENCH = "tests/data/scenes/workbench30.yaml"
TASK = "grasp bottle; pour beaker; release; grasp sponge; wipe tray; release"


def _chromium_or_skip():
    from afford.viewer.chromium import find_chromium

    if find_chromium() is None:
        pytest.skip("Debian's chromium is not installed (`make test-slow` installs it)")


@pytest.fixture(scope="module")
def workbench_log(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("workbench")
    assert run_guarded(cli, ["operator", WORKBENCH, "--task", TASK, "-q", "-o", str(d / "op.csv")]) == 0
    assert run_guarded(cli, ["simulate", WORKBENCH, "--operator", str(d / "op.csv"), "-q",
                             "-o", str(d / "log.csv")]) == 0
    return d / "log.csv"


def _png_size(path: Path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    assert head.startswith(b"\x89PNG")
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def test_the_exported_page_of_30_states_keeps_one_clock_and_opens_the_whole_machine(
        workbench_log, tmp_path, capfd):
    _chromium_or_skip()
    from afford.viewer.chromium import Browser

    spec = load_spec(WORKBENCH)
    assert len(spec["states"]) == 30
    page = tmp_path / "workbench.html"
    assert run_guarded(cli, ["view", WORKBENCH, "--log", str(workbench_log), "--export", str(page),
                             "--fps", "10", "--no-robot", "--port", "8411"]) == 0
    track = read_log(workbench_log)
    at = 5.0  # INTERACTION(bottle, beaker)
    want = track.state[track.index_at(at)]
    capfd.readouterr()
    png = tmp_path / "shot.png"
    assert run_guarded(cli, ["screenshot", str(page), "--time", str(at), "--wait", "2",
                             "-o", str(png)]) == 0
    said = capfd.readouterr().out
    assert f"t = {at:.2f} s, state {want}" in said and _png_size(png) == (1280, 800)
    with Browser(page.as_uri()) as b:
        assert b.wait_for("document.querySelector('[role=slider]') !== null", 60)  # the player
        # one clock: at every look the panel's time is the player's (its slider's)
        for _ in range(6):
            player, panel, state = b.eval(
                "[parseFloat(document.querySelector('[role=slider]').getAttribute('aria-valuenow')),"
                " parseFloat(document.getElementById('afford-t').textContent),"
                " document.getElementById('afford-state-name').textContent]")
            assert panel == pytest.approx(player, abs=0.006)  # simulate's log starts at 0.01 s
            k = track.index_at(panel + 1e-6)
            assert state in {track.state[j] for j in range(max(0, k - 10), k + 1)}  # frames at 10 fps
            time.sleep(0.7)
        # the neighbourhood: the current state lit once, its successors named
        cur, near = b.eval("[document.getElementById('afford-state-name').textContent, "
                           "[...document.querySelectorAll('#afford-fsm .afford-near-to [data-state]')]"
                           ".map(e => e.getAttribute('data-state'))]")
        assert set(near) == {t["dest"] for t in spec["transitions"] if t["source"] == cur}
        assert b.eval("document.querySelectorAll('#afford-fsm [data-current=\"1\"]').length") == 1
        # a click opens the whole machine: 30 states, the current one lit in orange, readable
        b.eval("document.querySelector('#afford-whole-box summary').click()")
        assert b.wait_for("document.getElementById('afford-whole').offsetHeight > 200", 10)
        assert b.eval("document.querySelectorAll('#afford-whole g.node[id^=fsm_state_]').length") == 30
        fills = b.eval("[...document.querySelectorAll('#afford-whole g.node[id^=fsm_state_] polygon, "
                       "#afford-whole g.node[id^=fsm_state_] path')].map(e => getComputedStyle(e).fill)")
        assert fills.count("rgb(255, 140, 0)") == 1
        size = b.eval("parseFloat(getComputedStyle(document.querySelector('#afford-whole g.node text')).fontSize)"
                      " * document.querySelector('#afford-whole svg').getBoundingClientRect().width"
                      " / document.querySelector('#afford-whole svg').viewBox.baseVal.width")
        assert size >= 10  # state names of 10 px and more
        w0 = b.eval("document.querySelector('#afford-whole svg').getBoundingClientRect().width")
        b.eval("document.querySelector('[data-afford-zoom=\"1.25\"]').click()")
        w1 = b.eval("document.querySelector('#afford-whole svg').getBoundingClientRect().width")
        assert w1 == pytest.approx(1.25 * w0, rel=0.01)


def _served(args: list[str], stream: str) -> tuple[subprocess.Popen, str]:
    proc = subprocess.Popen([sys.executable, "-m", "afford", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    pipe = proc.stderr if stream == "stderr" else proc.stdout
    assert pipe is not None
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        line = pipe.readline()
        if not line and proc.poll() is not None:
            pytest.fail(f"afford {args[0]} exited")
        m = re.search(r"(http://127\.0\.0\.1:\d+/\S*)", line)
        if m:
            return proc, m.group(1)
    proc.terminate()
    pytest.fail("no address printed")


FOLDER = ("[...document.querySelectorAll('*')].filter(e => (e.textContent || '').trim()"
          ".startsWith('the whole machine (30 states)')).pop()")
WHOLE_SHOWN = ("(function(){var w = document.getElementById('afford-whole'); if (!w) return 0;"
               " var r = w.getBoundingClientRect(); var x = document.elementFromPoint(r.left + r.width / 2, r.top + r.height / 2);"
               " return w.contains(x) ? r.width : 0;})()")


def _the_whole_machine_opens_over_the_view_and_closes(url: str) -> None:
    """A click on the folder shows the whole machine over the 3D view (on top: what is under
    a point of it is its own), the current state lit; another click hides it."""
    from afford.viewer.chromium import Browser

    with Browser(url) as b:
        assert b.wait_for("document.getElementById('afford-state-name') !== null", 120)
        assert b.eval(WHOLE_SHOWN) == 0
        b.eval(f"{FOLDER}.click()")
        assert b.wait_for(f"{WHOLE_SHOWN} > 600", 20), "the whole machine did not open wide"
        fills = b.eval("[...document.querySelectorAll('#afford-whole g.node[id^=fsm_state_] polygon, "
                       "#afford-whole g.node[id^=fsm_state_] path')].map(e => getComputedStyle(e).fill)")
        assert fills.count("rgb(255, 140, 0)") == 1
        b.eval(f"{FOLDER}.click()")
        assert b.wait_for(f"{WHOLE_SHOWN} === 0", 20), "the whole machine stayed over the view"


def _panel_rows(img: np.ndarray) -> np.ndarray:
    """Rows of the panel's column (the right 25 %) that carry ink (text, boxes)."""
    col = img[:, int(0.75 * img.shape[1]):int(0.98 * img.shape[1])]
    return np.nonzero((col.min(axis=2) < 150).sum(axis=1) > 3)[0]


@pytest.mark.parametrize("source", ["viewer", "udp://127.0.0.1:0"])
def test_a_live_run_of_30_states_shows_its_panel_from_the_top_and_is_shot(source, tmp_path, capfd):
    _chromium_or_skip()
    import matplotlib.image as mpimg

    proc, url = _served(["run", WORKBENCH, "--input", source, "--robot", "sim", "--view", "--seconds", "300",
                         "--log", str(tmp_path / "live.csv")], "stderr")
    try:
        _the_whole_machine_opens_over_the_view_and_closes(url)
        capfd.readouterr()
        png = tmp_path / "live.png"
        assert run_guarded(cli, ["screenshot", url, "--wait", "3", "-o", str(png)]) == 0
        assert "state FREE_MOTION" in capfd.readouterr().out
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    img = (mpimg.imread(str(png))[..., :3] * 255).astype(int)
    rows = _panel_rows(img)
    # the panel's text starts under its title bar and runs down without a blank stretch
    assert rows.size and rows[0] < 80
    text = rows[(rows > 60) & (rows < 600)]
    assert text.size and np.diff(text).max() < 60, "a blank area in the panel"
