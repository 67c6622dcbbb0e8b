"""The viewer: the log reader, the fixtures' drawn geometry against the law, the replay's
world, the panel, the live view's publish, and the viewer in a real headless Chromium."""

from __future__ import annotations

import math
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.constraints import Funnel
from afford.errors import DataError
from afford.robots import arms_of, known_robots, robot_data
from afford.runtime.load import load_spec
from afford.sim.operator_csv import read_operator
from afford.sim.replay import simulate
from afford.viewer.fixture_mesh import funnel_surface, rotation_wxyz
from afford.viewer.log_track import parse_probs, read_log
from afford.viewer.panel import fsm_html, probs_html
from afford.viewer.world import Frame, World

KITCHEN = "scenes/kitchen.yaml"
OPERATOR = "scenes/recordings/kitchen_operator.csv"


@pytest.fixture(scope="module")
def kitchen_log(tmp_path_factory) -> Path:
    log = tmp_path_factory.mktemp("view") / "kitchen.csv"
    simulate(KITCHEN, read_operator(OPERATOR), log=log)
    return log


@pytest.fixture(scope="module")
def world(kitchen_spec) -> World:
    return World(kitchen_spec)


# -- the log ---------------------------------------------------------------------------------

def test_the_kitchen_log_reads_back(kitchen_log):
    track = read_log(kitchen_log)
    assert len(track) > 500 and track.q.shape == (len(track), 7)
    assert track.states()[:3] == ["FREE_MOTION", "ACTION(lid)", "FREE_MOTION(lid)"]
    events = [e for evs in track.events for e in evs]
    assert events == ["intend:lid", "grasp", "intend:pot", "done", "release"]
    why = [w for ws in track.why for w in ws]
    assert "closed at the grasp point" in why
    assert track.index_at(track.t[10] + 1e-6) == 10 and track.index_at(-1.0) == 0


@pytest.mark.parametrize("edit, message", [
    (lambda rows: [rows[0].replace("ee_x", "eex")] + rows[1:], "missing column(s) ee_x"),
    (lambda rows: rows[:3] + [rows[3].replace(rows[3].split(",")[2], "nan", 1)] + rows[4:],
     ":4:1: a non-finite number"),
    (lambda rows: rows[:5] + [rows[2]] + rows[6:], ":6:1: time"),
    (lambda rows: rows[:1], "no rows"),
])
def test_a_bad_log_is_refused_with_its_line(kitchen_log, tmp_path, edit, message):
    rows = kitchen_log.read_text().splitlines()
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(edit(rows)) + "\n")
    with pytest.raises(DataError, match=re.escape(message)):
        read_log(bad)


def test_probabilities_parse_and_refuse_nonsense():
    assert parse_probs("lid=0.700;pot=0.300") == {"lid": 0.7, "pot": 0.3}
    for bad in ("lid", "lid=2", "=0.5", "lid=x"):
        with pytest.raises(ValueError):
            parse_probs(bad)


# -- the fixtures' geometry ------------------------------------------------------------------

unit = st.floats(-1, 1)


@settings(max_examples=60, deadline=None)
@given(radius=st.floats(0.02, 0.3), depth=st.floats(0.05, 0.8),
       axis=st.tuples(unit, unit, unit).filter(lambda a: math.hypot(*a) > 0.1),
       x=st.tuples(unit, unit, st.floats(0, 1)))
def test_the_drawn_funnel_bounds_what_the_law_does(radius, depth, axis, x):
    """Every constrained reference the law gives inside the funnel lies within the drawn horn."""
    f = Funnel.from_axis((0.5, 0.1, 0.0), axis, radius, depth)
    verts, faces = funnel_surface(f)
    a = np.asarray(verts, dtype=float) - f.point
    local = a @ f.frame
    assert faces.max() < len(verts) and np.all(local[:, 2] >= -1e-6)
    assert np.all(local[:, 2] <= depth + 1e-5)
    lateral = np.hypot(local[:, 0], local[:, 1])
    assert np.allclose(lateral, np.log1p(local[:, 2]) * radius, atol=1e-5)
    # a reference inside the capture volume, and the law's output for it
    p = f.point + f.frame @ np.array([x[0] * radius * 0.99, x[1] * radius * 0.99, x[2] * depth])
    if not f.inside(p):
        return
    c = f.local(f.apply(p))
    assert math.hypot(c[0], c[1]) <= math.log1p(max(c[2], 0.0)) * radius + 1e-9


def test_quaternions_of_rotations():
    for rot in (np.eye(3), np.diag([1.0, -1.0, -1.0]), np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1.0]])):
        w, x, y, z = rotation_wxyz(rot)
        back = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        assert np.allclose(back, rot)


# -- the replay's world ----------------------------------------------------------------------

def test_a_held_object_rides_with_the_gripper_and_stays_where_released(world, kitchen_log):
    track = read_log(kitchen_log)
    frames = world.frames(track)
    lid0 = world.nominal["lid"][:3, 3]
    held = [f for f in frames if f.state == "FREE_MOTION(lid)"]
    assert held and np.allclose(frames[0].objects["lid"], lid0)
    offsets = [f.ee - f.objects["lid"] for f in held]
    assert np.allclose(offsets, offsets[0]) and not np.allclose(held[-1].objects["lid"], lid0)
    last = frames[-1]
    assert last.state == "FREE_MOTION" and np.allclose(frames[-1].objects["lid"],
                                                       frames[-5].objects["lid"])
    assert np.allclose(last.objects["pot"], world.nominal["pot"][:3, 3])  # never held


def test_each_state_switches_on_its_slot(world):
    assert set(world.slots) == {"lid/grasp/funnel", "scoop/grasp/funnel", "pot/cover/funnel",
                                "pot/fill/region"}
    assert world.slot_of_state["INTERACTION(scoop, pot)"] == "pot/fill/region"
    f = Frame(0.0, "INTERACTION(lid, pot)", *(np.zeros(3),) * 3, np.zeros(7),
              objects={n: v[:3, 3] for n, v in world.nominal.items()},
              held_offset=np.array([0.0, 0.0, 0.05]))
    c = world.active_fixture(f)
    cover = world.slots["pot/cover/funnel"].constraint
    assert np.allclose(c.goal, cover.goal + [0.0, 0.0, 0.05])  # shifted to the held point


def test_the_panel_marks_the_current_state_and_escapes(world):
    out = fsm_html(world, "ACTION(lid)")
    assert out.count('data-current="1"') == 1
    assert re.search(r'data-current="1">ACTION\(lid\)<', out)
    assert "grasp → FREE_MOTION(lid)" in out
    f = Frame(0.0, "FREE_MOTION", *(np.zeros(3),) * 3, np.zeros(7), intent="<b>x",
              probs={"<script>": 0.5})
    assert "<script>" not in probs_html(f) and "&lt;script&gt;" in probs_html(f)


# -- live --------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", known_robots())
def test_each_robot_is_drawn_from_its_urdf_and_follows_the_arm(name):
    """Every link's visual of the robot's URDF is loaded (its package:// meshes found), the drawn tool
    is where the IK's kinematics put it, and a new arm configuration moves only the arm."""
    import xml.etree.ElementTree as ET

    import viser

    from afford.ik.kinematics import Kinematics
    from afford.ik.robot import load_arm, urdf_file
    from afford.viewer.robot_mesh import RobotVisual

    server = viser.ViserServer(host="127.0.0.1", port=8189, verbose=False)
    try:
        for arm in arms_of(name) or ("",):
            model = load_arm(arm or None, name)
            links = [link for link in ET.parse(urdf_file(model)).getroot().iter("link")
                     if any(v.find("geometry") is not None for v in link.iter("visual"))]
            drawn = RobotVisual(server, model, root=f"/robot_{arm}")
            # yourdfpy joins the visuals of one link into one mesh (SO-100's part and its motor cover)
            assert len(drawn.urdf.scene.graph.nodes_geometry) >= len(links)
            lo, hi = model.sample_range()
            q = lo + (hi - lo) * np.linspace(0.3, 0.7, model.n)
            before = [f.wxyz.copy() for f in drawn.view._joint_frames]
            drawn.show(q)
            after = [f.wxyz.copy() for f in drawn.view._joint_frames]
            moved = sum(not np.allclose(a, b) for a, b in zip(before, after))
            assert 1 <= moved <= model.n  # the teleoperated arm's joints, nothing else
            tool = robot_data(name, arm or None)
            if tool.tool in drawn.urdf.link_map and not any(tool.tool_offset):
                drawn.urdf.update_cfg(drawn.cfg)
                at = drawn.urdf.get_transform(tool.tool)[:3, 3]
                assert at == pytest.approx(Kinematics(model).fk(q)[0], abs=1e-9)
    finally:
        server.stop()


def test_live_view_publish_never_waits_for_the_viewer_and_the_viewer_follows(tmp_path):
    import os
    import signal
    import threading

    import afford
    from afford.viewer import LiveView

    sup = afford.Supervisor(KITCHEN)
    live = LiveView(sup, scene=KITCHEN, rate=50, port=8190, robot=False)  # its own process
    rec = read_operator(OPERATOR)
    published = []

    def loop():
        for k in range(len(rec.t)):
            r = sup.step(float(rec.t[k]), rec.x[k], float(rec.gripper[k]))
            live.publish(r, float(rec.t[k]), float(rec.gripper[k]))
            published.append(k)
            if sup.state == "ACTION(lid)" and len(published) > 50:
                break

    try:
        assert live.url.startswith("http://127.0.0.1:")  # waits for the viewer process
        viewer = live._proc.pid
        os.kill(viewer, signal.SIGSTOP)  # the viewer frozen (a copy into shared memory needs no reader)
        try:
            ticks = threading.Thread(target=loop, daemon=True)
            ticks.start()
            ticks.join(timeout=120)
            assert not ticks.is_alive(), f"publish waited for a stopped viewer after {len(published)} ticks"
        finally:
            os.kill(viewer, signal.SIGCONT)
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and live.shown_state != sup.state:
            time.sleep(0.05)
        assert live.shown_state == sup.state == "ACTION(lid)"
        assert live.drawn >= 1
    finally:
        live.close()


@pytest.mark.slow  # the viewer's own process and a recording made for it: about 10 s
def test_live_view_shows_the_supervisors_object_states(tmp_path):
    import afford
    from afford.cli import cli
    from afford.cli.common import run_guarded
    from afford.viewer import LiveView

    rec_file = tmp_path / "op.csv"
    assert run_guarded(cli, ["operator", "scenes/workshop.afford", "--task", "grasp key; unlock lock; release",
                             "-o", str(rec_file)]) == 0
    sup = afford.Supervisor("scenes/workshop.afford")
    live = LiveView(sup, scene="scenes/workshop.afford", rate=50, port=8197, robot=False)
    try:
        assert live.url  # waits for the viewer process
        rec = read_operator(rec_file)
        first = None
        for k in range(len(rec.t)):
            r = sup.step(float(rec.t[k]), rec.x[k], float(rec.gripper[k]))
            live.publish(r, float(rec.t[k]), float(rec.gripper[k]))
            if first is None and k > 5:
                deadline = time.monotonic() + 30
                while time.monotonic() < deadline and not live.shown_object_states:
                    time.sleep(0.05)
                first = live.shown_object_states
            if sup.object_states["lock"] == "open":
                break
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and live.shown_object_states != {"lock": "open"}:
            time.sleep(0.05)
        assert first == {"lock": "closed"} and live.shown_object_states == {"lock": "open"}
        assert sup.world.changes[-1][1:] == ("lock", "open", "unlock done")
    finally:
        live.close()


# -- in a real browser ---------------------------------------------------------------------------

def _chromium_or_skip():
    from chromium_cdp import find_chromium

    if find_chromium() is None:
        pytest.skip("Debian's chromium is not installed (`make test-slow` installs it as root with "
                    "apt-get); the viewer's browser test needs a real browser")


def _pixels(path: Path) -> np.ndarray:
    import matplotlib.image as mpimg

    return (mpimg.imread(str(path))[..., :3] * 255).astype(int)


def _robot_pixels(img: np.ndarray) -> int:
    """Pixels of Baxter's red shell (red well above green and blue) in the 3D view.

    The panel (right 30 % of the window, with its own red and orange marks) and the
    notification corner at the top left are left out.
    """
    h, w, _ = img.shape
    view = img[:, : int(0.7 * w)].copy()
    view[: int(0.3 * h), : int(0.25 * w)] = 255
    r, g, b = view[..., 0], view[..., 1], view[..., 2]
    return int(np.count_nonzero((r > 120) & (r > g + 50) & (r > b + 50)))


@pytest.fixture
def served(kitchen_log):
    proc = subprocess.Popen(
        [sys.executable, "-m", "afford", "view", KITCHEN, "--log", str(kitchen_log),
         "--port", "8191"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    url = None
    deadline = time.monotonic() + 60
    assert proc.stdout is not None
    while url is None and time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line and proc.poll() is not None:
            pytest.fail(f"afford view exited: {proc.stderr.read() if proc.stderr else ''}")
        m = re.search(r"viewer at (http://127\.0\.0\.1:\d+/)", line)
        url = m.group(1) if m else None
    try:
        assert url, "afford view printed no address"
        yield url
    finally:
        proc.terminate()
        proc.wait(timeout=10)


@pytest.mark.slow  # software WebGL's first frames on a shared 2-core machine: 1-3 min
def test_the_viewer_shows_the_robot_and_the_state_in_chromium(served, tmp_path):
    _chromium_or_skip()
    from chromium_cdp import Browser

    with Browser(served) as b:
        assert b.wait_for("document.getElementById('afford-state-name') !== null", 40)
        assert b.eval("document.getElementById('afford-state-name').textContent") == "FREE_MOTION"
        # the state machine is drawn, the current state lit (and only it)
        assert b.eval("[...document.querySelectorAll('#afford-fsm [data-current=\"1\"] title')]"
                      ".map(e => e.textContent).join('|')") == "FREE_MOTION"
        assert b.eval("document.querySelectorAll('#afford-fsm g.node').length") == 8  # 7 + start
        # the robot's meshes arrive after the panel: wait until its red shell is drawn
        shot = tmp_path / "replay.png"
        deadline = time.monotonic() + 200
        while True:
            img = _pixels(b.screenshot(shot))
            if _robot_pixels(img) > 2000 or time.monotonic() > deadline:
                break
            time.sleep(2.0)
        dom = b.dom()
    assert img.std() > 10, "the screenshot is blank"
    assert _robot_pixels(img) > 2000, "no robot in the picture"
    assert "afford-state-name" in dom and "INTERACTION(lid, pot)" in dom


@pytest.mark.slow
def test_the_export_opens_in_chromium_without_afford(kitchen_log, tmp_path):
    _chromium_or_skip()
    from chromium_cdp import Browser

    out = tmp_path / "kitchen.html"
    subprocess.run([sys.executable, "-m", "afford", "view", KITCHEN, "--log", str(kitchen_log),
                    "--export", str(out), "--fps", "5", "--port", "8192"], check=True,
                   capture_output=True, text=True, timeout=180)
    text = out.read_text()
    assert "__VISER_EMBED_DATA__" in text and "http://" not in text.split("__VISER_EMBED")[1][:200]
    # the panel is in the file itself, at the first frame, before any script runs
    assert '<span id="afford-state-name">FREE_MOTION</span>' in text
    assert text.count('class="afford-run"') == 6  # the kitchen log's six runs of states
    with Browser(out.as_uri()) as b:
        assert b.wait_for("document.getElementById('afford-state-name') !== null", 60)
        # the recording plays (and loops): the panel follows it, the picture lights each state
        seen: dict[str, str] = {}
        deadline = time.monotonic() + 150
        while len(seen) < 4 and time.monotonic() < deadline:
            name, lit = b.eval(
                "[document.getElementById('afford-state-name').textContent,"
                " (document.querySelector('#afford-fsm [data-current=\"1\"] title') || {}).textContent]")
            seen[name] = lit
            time.sleep(0.3)
        shot = tmp_path / "export.png"
        deadline = time.monotonic() + 200
        while True:
            img = _pixels(b.screenshot(shot))
            if _robot_pixels(img) > 2000 or time.monotonic() > deadline:
                break
            time.sleep(2.0)
        events = b.eval("document.getElementById('afford-events').textContent")
    assert len(seen) >= 4 and {"FREE_MOTION", "ACTION(lid)", "FREE_MOTION(lid)"} <= set(seen), seen
    assert all(lit == name for name, lit in seen.items()), seen
    assert "intend:lid" in events or "none yet" in events
    assert img.std() > 10 and _robot_pixels(img) > 2000


# -- shapes, the command line ---------------------------------------------------------------------

SHAPED = """afford: 1
scene: shaped
robot: {name: baxter, actions: [grasp]}
objects:
  - name: pot
    pose: {position: [0.8, 0.25, -0.05]}
    shape: {kind: cylinder, radius: 0.09, height: 0.12, offset: [0, 0, 0.06]}
    slots: [{name: grasp, region: {center: [0, 0, 0.16], size: [0.1, 0.1, 0.1]}}]
  - name: cup
    pose: {position: [0.7, 0.0, -0.05]}
    shape: {kind: mesh, file: meshes/cup.stl, scale: 0.5}
    slots: [grasp]
  - name: tray
    slots: [grasp]
"""


def test_scene_shapes_are_drawn_and_a_missing_mesh_is_refused(tmp_path):
    import trimesh

    from afford.viewer.app import Viewer, scene_shapes

    scene = tmp_path / "shaped.yaml"
    scene.write_text(SHAPED)
    (tmp_path / "meshes").mkdir()
    trimesh.creation.box(extents=(0.1, 0.1, 0.1)).export(str(tmp_path / "meshes/cup.stl"))
    shapes, base = scene_shapes(scene)
    assert set(shapes) == {"pot", "cup"} and shapes["pot"].radius == 0.09 and base == tmp_path
    world = World(load_spec(scene))
    viewer = Viewer(world, "shaped", shapes, base, robot=False, port=8193)
    try:
        f = Frame(0.0, "FREE_MOTION", *(np.zeros(3),) * 3, np.zeros(7),
                  objects={n: v[:3, 3] for n, v in world.nominal.items()})
        viewer.show(f)
        assert viewer.state_label.text.startswith("FREE_MOTION")
    finally:
        viewer.stop()
    (tmp_path / "meshes/cup.stl").unlink()
    with pytest.raises(DataError, match="cup.stl"):
        Viewer(world, "shaped", shapes, base, robot=False, port=8194).stop()


def test_plot_writes_a_picture_and_refuses_a_bad_log(kitchen_log, tmp_path):
    from click.testing import CliRunner

    from afford.cli import cli

    out = tmp_path / "log.png"
    r = CliRunner().invoke(cli, ["plot", str(kitchen_log), "--scene", KITCHEN, "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert out.read_bytes().startswith(b"\x89PNG") and out.stat().st_size > 20_000
    bad = tmp_path / "bad.csv"
    bad.write_text("t,state\n0,FREE_MOTION\n")
    run = subprocess.run([sys.executable, "-m", "afford", "plot", str(bad), "-o", str(out)],
                         capture_output=True, text=True, check=False)
    assert run.returncode == 2 and f"{bad}:1:1: missing column(s)" in run.stderr
    assert "Traceback" not in run.stderr


def test_view_refuses_a_log_of_another_scene_and_export_without_log(kitchen_log, tmp_path):
    run = subprocess.run([sys.executable, "-m", "afford", "view", "scenes/locks.yaml", "--log",
                          str(kitchen_log), "--no-robot", "--port", "8195"],
                         capture_output=True, text=True, timeout=120, check=False)
    assert run.returncode == 2 and "not in scenes/locks.yaml" in run.stderr
    run = subprocess.run([sys.executable, "-m", "afford", "view", KITCHEN, "--export",
                          str(tmp_path / "x.html"), "--no-robot", "--port", "8196"],
                         capture_output=True, text=True, timeout=120, check=False)
    assert run.returncode == 2 and "--log" in run.stderr and "Traceback" not in run.stderr


@pytest.mark.slow  # a whole replay recorded: about 10 s
def test_the_export_prints_only_what_it_wrote(kitchen_log, tmp_path, capfd):
    from afford.cli import cli
    from afford.cli.common import run_guarded

    out = tmp_path / "kitchen.viser"
    code = run_guarded(cli, ["view", KITCHEN, "--log", str(kitchen_log), "--export", str(out), "--fps", "1",
                             "--port", "8195"])
    printed = capfd.readouterr().out
    assert code == 0 and out.stat().st_size > 0
    assert printed.splitlines() == [line for line in printed.splitlines() if line.startswith("wrote ")] != []
    assert "http://" not in printed and "Server stopped" not in printed  # no banner
