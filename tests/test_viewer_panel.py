"""The viewer's panel without a browser: the state machine's picture (one state lit, cached,
the list past the bound) and the run-time object states a
replay shows (from the log's `world` column, or from the `done` effects of a log without it)."""

from __future__ import annotations

import csv
import html
import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from afford.cli import cli
from afford.errors import DataError
from afford.runtime.load import load_spec
from afford.viewer import fsm_picture
from afford.viewer.fsm_picture import FsmPicture
from afford.viewer.log_track import read_log
from afford.viewer.panel import fsm_html, objects_html, whole_html, whole_lit_html
from afford.viewer.world import World

WORKSHOP = "scenes/workshop.afford"
KITCHEN = "scenes/kitchen.yaml"


def _lit(svg: str) -> list[str]:
    """The names of the states drawn lit in a dot picture (their <title>)."""
    return re.findall(r'data-current="1">\s*<title>([^<]*)</title>', svg)


@pytest.fixture(scope="module")
def kitchen_picture(kitchen_spec) -> FsmPicture:
    return FsmPicture(kitchen_spec)


def test_each_state_gets_its_own_picture_with_only_it_lit(kitchen_picture):
    pic = kitchen_picture
    assert pic.fits  # 7 states: drawn whole in the panel
    for name in pic.names:
        svg = pic.svg(name)
        assert _lit(svg) == [name.replace("&", "&amp;")]
        assert svg.startswith('<svg width="100%"') and "<?xml" not in svg and "<!--" not in svg
    assert pic.svg("ACTION(lid)") is pic.svg("ACTION(lid)")  # cached: a change swaps a string
    svg = pic.svg("FREE_MOTION")
    # the arrows carry their triggers
    for trigger in ("intend lid", "grasp", "leave", "release", "intend pot", "done"):
        assert f">{trigger}</text>" in svg
    # the same layout for every state: only the style rule and the mark differ
    a, b = pic.svg("FREE_MOTION"), pic.svg("ACTION(scoop)")
    strip = re.compile(r"<style>.*?</style>| data-current=\"1\"")
    assert strip.sub("", a) == strip.sub("", b)


def test_the_panel_shows_the_picture_and_keeps_the_state_label(kitchen_picture):
    world = World(load_spec(KITCHEN))
    out = fsm_html(world, "FREE_MOTION(lid)", kitchen_picture)
    assert '<span id="afford-state-name">FREE_MOTION(lid)</span>' in out
    assert '<div id="afford-fsm" data-current-state="FREE_MOTION(lid)"' in out and "<svg" in out
    assert "release → FREE_MOTION" in out and "intend:pot → INTERACTION(lid, pot)" in out


WORKBENCH = "tests/data/scenes/workbench30.yaml"  # 30 states, 58 transitions


@pytest.fixture(scope="module")
def workbench() -> tuple[World, FsmPicture]:
    world = World(load_spec(WORKBENCH))
    return world, FsmPicture(world.spec)


def _near_states(out: str, side: str) -> set[str]:
    rows = re.findall(rf'class="afford-near-{side}"[^>]*>(.*?)</div>', out)
    return {html.unescape(n) for row in rows for n in re.findall(r'data-state="([^"]*)"', row)}


def test_a_machine_too_big_for_the_panel_shows_the_current_state_and_its_neighbours(workbench):
    world, pic = workbench
    assert len(world.states) == 30 and pic.laid_out and not pic.fits and pic.svg("FREE_MOTION") == ""
    assert not FsmPicture(load_spec("scenes/lab.yaml")).fits  # 10 states squeezed: text under 9 px
    spec = world.spec.to_dict()
    for state in ("FREE_MOTION", "FREE_MOTION(bottle)", "INTERACTION(key, box)"):
        out = fsm_html(world, state, pic)
        assert "<svg" not in out and re.findall(r'data-current="1" data-state="([^"]*)"', out) == [
            html.escape(state)]
        assert _near_states(out, "to") == {t["dest"] for t in spec["transitions"] if t["source"] == state}
        assert _near_states(out, "from") == {t["source"] for t in spec["transitions"]
                                             if t["dest"] == state and t["source"] != state}
    # one row per trigger: FREE_MOTION is left by seven `leave`s and seven `release`s
    assert fsm_html(world, "FREE_MOTION", pic).count('class="afford-near-from"') == 2


def test_the_whole_machine_is_one_picture_lit_by_a_separate_rule(workbench):
    world, pic = workbench
    whole = whole_html(world, pic)
    assert len(re.findall(r'<g id="fsm_state_\d+" class="node"', whole)) == 30
    assert "data-current" not in whole and "<style" not in whole  # it never changes
    width = float(re.search(r'<svg width="([0-9.]+)px"', whole).group(1))
    assert width == pytest.approx(pic.whole_pt[0] * 4 / 3 * fsm_picture.WHOLE_SCALE, abs=1)
    k = world.states.index("ACTION(key)")
    lit = whole_lit_html(world, "ACTION(key)", pic)
    assert f"#afford-whole #fsm_state_{k} polygon" in lit and set(re.findall(r"fsm_state_\d+", lit)) == {f"fsm_state_{k}"}
    assert whole_lit_html(world, "NO SUCH STATE", pic) == "<style></style>"


def test_past_the_layout_bound_the_whole_machine_is_a_list(monkeypatch):
    world = World(load_spec("scenes/lab.yaml"))
    monkeypatch.setattr(fsm_picture, "MAX_LAID_OUT", len(world.states))
    pic = FsmPicture(world.spec)
    assert not pic.laid_out and not pic.fits and pic.whole() == ""
    whole = whole_html(world, pic)
    assert "<svg" not in whole and whole.count("<tr>") == len(world.states)
    k = world.states.index(world.states[3])
    assert f"#afford-list-{k}{{" in whole_lit_html(world, world.states[3], pic)
    assert f'id="afford-list-{k}"' in whole


def test_a_small_machine_lights_its_one_state_in_the_current_colour():
    pic = FsmPicture(load_spec("scenes/button.afford"))
    lit = pic.svg("ACTION(button)")
    plain = pic.svg("NO SUCH STATE")  # a state the spec lacks: the picture with none lit
    assert lit != plain and "<svg" in lit and _lit(lit) == ["ACTION(button)"] and _lit(plain) == []
    assert lit.lower().count(fsm_picture.CURRENT) == 1 and plain.lower().count(fsm_picture.CURRENT) == 0


# -- object states in a replay ---------------------------------------------------------------

@pytest.fixture(scope="module")
def workshop_log(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("workshop")
    run = CliRunner()
    r = run.invoke(cli, ["operator", WORKSHOP, "--task",
                         "grasp key; unlock lock; grasp key; lock lock; release", "-o", str(d / "op.csv")])
    assert r.exit_code == 0, r.output
    r = run.invoke(cli, ["simulate", WORKSHOP, "--operator", str(d / "op.csv"), "-o", str(d / "log.csv"),
                         "--events", str(d / "events.jsonl"), "-q"])
    assert r.exit_code == 0, r.output
    return d / "log.csv"


def _changes(frames) -> list[tuple[str, str]]:
    out, last = [], None
    for f in frames:
        now = dict(f.object_states)
        if now != last:
            out.append((now["lock"], f.object_why["lock"].split(" at ")[0]))
            last = now
    return out


def test_the_replay_shows_the_run_times_object_states(workshop_log):
    world = World(load_spec(WORKSHOP))
    track = read_log(workshop_log)
    assert track.world is not None and track.world[0] == {"lock": "closed"}
    frames = world.frames(track)
    assert _changes(frames) == [("closed", "initial"), ("open", "unlock done"), ("closed", "lock done")]
    # the panel of a frame after unlocking says so
    f = next(f for f in frames if f.object_states["lock"] == "open")
    out = objects_html(world, f)
    assert '<span data-object-state="lock"><b>open</b></span>' in out and "unlock done at" in out


def test_a_log_without_the_world_column_follows_the_done_effects(workshop_log, tmp_path):
    with workshop_log.open(newline="") as f:
        rows = list(csv.reader(f))
    i = rows[0].index("world")
    old = tmp_path / "old.csv"
    with old.open("w", newline="") as f:
        csv.writer(f).writerows([r[:i] + r[i + 1:] for r in rows])
    world = World(load_spec(WORKSHOP))
    track = read_log(old)
    assert track.world is None
    new = world.frames(read_log(workshop_log))
    derived = world.frames(track)
    assert [f.object_states for f in derived] == [f.object_states for f in new]
    assert _changes(derived) == [("closed", "initial"), ("open", "unlock done"), ("closed", "lock done")]


def test_an_observed_state_shows_as_observed(tmp_path):
    states = tmp_path / "states.csv"
    states.write_text("t,object,state\n0,lock,open\n")
    run = CliRunner()
    r = run.invoke(cli, ["operator", WORKSHOP, "--task", "grasp key; release", "-o", str(tmp_path / "op.csv")])
    assert r.exit_code == 0, r.output
    r = run.invoke(cli, ["simulate", WORKSHOP, "--operator", str(tmp_path / "op.csv"), "--states",
                         str(states), "-o", str(tmp_path / "log.csv"), "-q"])
    assert r.exit_code == 0, r.output
    frames = World(load_spec(WORKSHOP)).frames(read_log(tmp_path / "log.csv"))
    assert frames[0].object_states == {"lock": "open"}
    assert frames[-1].object_why["lock"].startswith("observed at 0.0")


@pytest.mark.parametrize("cell, message", [("lock=ajar", "lock=ajar"), ("door=open", "door=open"),
                                           ("lock", "bad object state")])
def test_a_bad_world_column_is_refused(workshop_log, tmp_path, cell, message):
    with workshop_log.open(newline="") as f:
        rows = list(csv.reader(f))
    i = rows[0].index("world")
    rows[5][i] = cell
    bad = tmp_path / "bad.csv"
    with bad.open("w", newline="") as f:
        csv.writer(f).writerows(rows)
    with pytest.raises(DataError, match=re.escape(message)):
        World(load_spec(WORKSHOP)).frames(read_log(bad))


def test_the_exported_panel_keeps_hostile_log_text_out_of_the_markup(kitchen_picture):
    import numpy as np

    from afford.viewer.export_panel import panel_page
    from afford.viewer.world import Frame

    world = World(load_spec(KITCHEN))
    evil = "</script><script>alert(1)</script><!--"
    z = np.zeros(3)
    frames = [Frame(0.0, "FREE_MOTION", z, z, z, np.zeros(7), intent=evil, probs={evil: 0.5}),
              Frame(0.5, "ACTION(lid)", z, z, z, np.zeros(7), events=("intend:lid",), why=(evil,))]
    page = panel_page(world, frames, evil, kitchen_picture)
    assert "<script>alert" not in page and "<!--" not in page
    assert page.count("<script>") == 1 and page.count("</script>") == 1
    assert page.count('class="afford-run"') == 2


# -- afford screenshot's bad input (no browser needed) -------------------------------------------

@pytest.mark.parametrize("args, message", [
    (["http://192.0.2.1:8080/"], "only a viewer on this machine"),
    (["no-such-page.html"], "no such file"),
    (["x.html", "--size", "big"], "WIDTHxHEIGHT"),
    (["x.html", "--size", "10x10"], "200..4096"),
])
def test_screenshot_refuses_a_page_beyond_this_machine_and_bad_sizes(tmp_path, args, message):
    from cli_in_process import afford

    (tmp_path / "x.html").write_text("<html></html>")
    r = afford("screenshot", *args, "-o", "shot.png", cwd=tmp_path)
    assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "shot.png").exists()
