"""`afford check` and `afford compile` warn (exit 0, at file:line:col) before a likely mistake:
an object beyond the robot's reach, overlapping funnels, a state change that leaves the hand in
another funnel; the bundled scenes' artefacts do not change."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from afford.robots import known_robots, reach_of
from tests.cli_in_process import afford

SCENES = Path("scenes")
WITH_WARNINGS = {"drawer.yaml", "locks.yaml"}  # each explained in the tests below


def _warnings(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if ": warning: " in line]


def _line_col(text: str, needle: str, nth: int = 0) -> str:
    """`line:col` of the `nth` occurrence of `needle` in `text` (1-based, as the warnings give it)."""
    starts = [m.start() for m in re.finditer(re.escape(needle), text)]
    before = text[: starts[nth]]
    return f"{before.count(chr(10)) + 1}:{starts[nth] - (before.rfind(chr(10)) + 1) + 1}"


def test_drawer_warns_that_the_push_funnel_catches_the_hand_after_the_pull() -> None:
    text = (SCENES / "drawer.yaml").read_text()
    r = afford("check", "scenes/drawer.yaml")
    assert r.returncode == 0, r.stderr
    (w,) = _warnings(r.stderr)
    push_funnel = _line_col(text, "{point: [-32, 0, 0]")
    assert w.startswith(f"scenes/drawer.yaml:{push_funnel}: warning: after 'pull' (line {_line_col(text, 'pull   ')})")
    assert "makes 'drawer' 'open'" in w and "inside the funnel of 'push'" in w


def test_a_scene_in_centimetres_without_units_warns_about_reach(tmp_path: Path) -> None:
    text = (SCENES / "drawer.yaml").read_text().replace("units: {length: cm, angle: deg}\n", "")
    (tmp_path / "cm.yaml").write_text(text)
    for command in (["check", "cm.yaml"], ["compile", "-q", "-o", "out", "cm.yaml"]):
        r = afford(*command, cwd=tmp_path)
        assert r.returncode == 0, r.stderr
        reach = [w for w in _warnings(r.stderr) if "beyond the robot's reach" in w]
        assert len(reach) == 2, r.stderr  # the drawer and the cup
        assert reach[0].startswith(f"cm.yaml:{_line_col(text, '[75, 0, -15]')}: warning: object 'drawer' is beyond")
        assert "76.5 m from the base" in reach[0] and "are its units right? (`units: {length: cm}`)" in reach[0]
    assert (tmp_path / "out" / "graph.json").is_file()


def test_overlapping_funnels_warn_at_the_second_one(tmp_path: Path) -> None:
    text = (
        "afford: 1\nscene: s\nrobot: {name: panda, actions: [grasp]}\nobjects:\n"
        "  - name: a\n    pose: {position: [0.5, 0, 0]}\n    slots: [{name: grasp, approach: {radius: 0.05}}]\n"
        "  - name: b\n    pose: {position: [0.55, 0, 0]}\n    slots: [{name: grasp, approach: {radius: 0.05}}]\n"
        "  - name: c\n    pose: {position: [0.5, 0.4, 0]}\n    slots: [{name: grasp, approach: {radius: 0.05}}]\n")
    (tmp_path / "s.yaml").write_text(text)
    r = afford("check", "s.yaml", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    (w,) = _warnings(r.stderr)  # c is 40 cm away from both: no warning of it
    a, b = (_line_col(text, "{radius: 0.05}", i) for i in (0, 1))
    assert w.startswith(f"s.yaml:{b}: warning: the funnel of 'grasp' of b overlaps the funnel of 'grasp' of a (line {a})")


def test_past_the_bound_the_overlap_test_is_skipped_with_a_note(tmp_path: Path) -> None:
    from afford.compiler.likely_mistakes import MAX_PAIRED_FUNNELS

    objects = "".join(f"  - name: o{i}\n    pose: {{position: [0.5, 0, 0]}}\n    slots: [grasp]\n"
                      for i in range(MAX_PAIRED_FUNNELS + 1))  # all in one place: every pair overlaps
    (tmp_path / "s.yaml").write_text(f"afford: 1\nscene: s\nrobot: {{name: panda, actions: [grasp]}}\nobjects:\n{objects}")
    r = afford("check", "s.yaml", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    (w,) = _warnings(r.stderr)  # at the first funnel past the bound (its bare slot label)
    line = 5 + 3 * MAX_PAIRED_FUNNELS + 2
    assert w == (f"s.yaml:{line}:13: warning: {MAX_PAIRED_FUNNELS + 1} funnels: the test for overlapping funnels "
                 f"is skipped beyond {MAX_PAIRED_FUNNELS}")


def test_locks_warns_of_its_toggle_and_its_grasp_at_the_keyhole() -> None:
    # unlock and lock share the keyhole, so after either the hand is at the other's goal, and
    # the open padlock's bare `grasp` (the default funnel) holds the lock funnel
    r = afford("check", "scenes/locks.yaml")
    assert r.returncode == 0
    ws = _warnings(r.stderr)
    assert sum("after 'unlock'" in w for w in ws) == 2 and sum("after 'lock'" in w for w in ws) == 1
    assert sum("overlaps" in w for w in ws) == 1


@pytest.mark.parametrize("scene", sorted(p.name for p in SCENES.iterdir() if p.suffix in (".yaml", ".afford")))
def test_the_other_bundled_scenes_warn_of_nothing_and_compile_as_generated(scene: str) -> None:
    r = afford("compile", "--check", "-q", f"scenes/{scene}")
    assert r.returncode == 0, r.stdout + r.stderr  # the artefacts are byte-identical to generated/
    if scene not in WITH_WARNINGS:
        assert _warnings(r.stderr) == []


def test_every_known_robot_has_a_reach() -> None:
    reaches = {name: reach_of(name) for name in known_robots()}
    assert all(r is not None and 0.3 < r < 3.0 for r in reaches.values()), reaches
    assert reach_of("no-such-robot") is None


def test_the_data_files_reach_bounds_the_chain() -> None:
    from afford.ik.reach import reach_bound
    from afford.ik.robot import load_arm
    from afford.robots import arms_of

    for name in known_robots():
        arms = arms_of(name)
        bound = max(reach_bound(load_arm(a, name)) for a in (arms or (None,)))
        reach = reach_of(name)
        assert reach is not None and bound <= reach < bound + 0.01, (name, bound, reach)
