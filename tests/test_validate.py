"""Invalid scenes: each file in tests/invalid/ names the position and message it must produce."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from afford.errors import SceneError
from afford.scene.reader import load_scene, load_scene_with_warnings, loads_scene

INVALID = sorted((Path(__file__).parent / "invalid").glob("*.yaml"))
SCENES = sorted((Path(__file__).parent.parent / "scenes").glob("*.yaml"))


def expectation(path: Path) -> tuple[int, int, str]:
    m = re.match(r"# expect: (\d+):(\d+) (.+)", path.read_text().splitlines()[0] if path.stat().st_size else "")
    assert m, f"{path} must start with '# expect: LINE:COL message'"
    return int(m[1]), int(m[2]), m[3]


@pytest.mark.parametrize("path", INVALID, ids=lambda p: p.stem)
def test_invalid_scene_reports_position_and_message(path: Path) -> None:
    line, col, message = expectation(path)
    with pytest.raises(SceneError) as info:
        load_scene(path)
    first = info.value.diagnostics[0]
    assert (first.span.line, first.span.col) == (line, col), str(info.value)
    assert message in first.message
    assert str(first).startswith(f"{path}:{line}:{col}: ")


def test_every_problem_is_reported_at_once() -> None:
    text = """afford: 1
scene: s
robot: {name: baxter, actions: [grasp]}
objects:
  - name: a
    colour: red
  - name: a
    pose: {position: [0, 0]}
  - name: 3b
"""
    with pytest.raises(SceneError) as info:
        loads_scene(text, "x.yaml")
    lines = [d.span.line for d in info.value.diagnostics]
    assert lines == [6, 7, 8, 9]


def test_units_are_resolved_to_metres_and_radians() -> None:
    text = """afford: 1
scene: s
units: {length: cm, angle: deg}
robot: {name: baxter, actions: [grasp]}
objects:
  - name: a
    pose: {position: [10, 20, 30], rpy: [0, 0, 90]}
    slots:
      - name: grasp
        approach: {point: [0, 0, 5 mm], radius: 4, depth: 0.2 m, axis: [0, 0, 2]}
"""
    scene, _ = loads_scene(text, "u.yaml")
    obj = scene.objects[0]
    assert obj.pose.position == pytest.approx((0.1, 0.2, 0.3))
    assert obj.pose.rpy == pytest.approx((0, 0, 1.5707963267948966))
    funnel = obj.slots[0].approach
    assert funnel.point == pytest.approx((0, 0, 0.005))
    assert funnel.radius == pytest.approx(0.04) and funnel.depth == pytest.approx(0.2)
    assert funnel.axis == (0.0, 0.0, 1.0)  # normalised


def test_warnings_do_not_fail_and_name_the_place() -> None:
    text = """afford: 1
scene: s
robot: {name: baxter, actions: [grasp, poke]}
objects:
  - name: pot
    actions: [cover]
    slots: [fill]
  - name: lid
    slots: [cover]
"""
    _scene, warnings = loads_scene(text, "w.yaml")
    messages = [str(w) for w in warnings]
    assert any(m.startswith("w.yaml:3:40: warning: the robot has the action 'poke'") for m in messages), messages
    assert any("robot cannot hold 'pot'" in m and m.startswith("w.yaml:6:15") for m in messages), messages


def test_oversized_file_is_refused_without_reading_it(tmp_path: Path) -> None:
    big = tmp_path / "big.yaml"
    big.write_bytes(b"#" * (1 << 20) + b"\nafford: 1\n")
    with pytest.raises(SceneError, match="at most 1048576 bytes"):
        load_scene(big)


def test_not_utf8_names_the_position(tmp_path: Path) -> None:
    bad = tmp_path / "latin.yaml"
    bad.write_bytes(b"afford: 1\nscene: caf\xe9\n")
    with pytest.raises(SceneError) as info:
        load_scene(bad)
    assert info.value.diagnostics[0].span[1:] == (2, 11)


def test_deep_nesting_is_refused_with_a_position(tmp_path: Path) -> None:
    deep = tmp_path / "deep.yaml"
    deep.write_text("afford: 1\nscene: " + "[" * 3000 + "]" * 3000 + "\n")
    with pytest.raises(SceneError) as info:
        load_scene(deep)
    assert info.value.diagnostics[0].span.line == 2


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.stem)
def test_shipped_scenes_are_valid_without_warnings(path: Path) -> None:
    scene, warnings = load_scene_with_warnings(path)
    assert scene.objects
    assert not [w for w in warnings if w.severity == "error"]
    from afford.compiler.likely_mistakes import likely_mistakes
    from tests.test_likely_mistakes import WITH_WARNINGS

    # drawer and locks warn of a likely mistake (tests/test_likely_mistakes.py says which), nothing else
    expected = likely_mistakes(scene) if path.name in WITH_WARNINGS else []
    assert warnings == expected, warnings
