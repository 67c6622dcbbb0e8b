"""Numbers at and past every bound: compile and run time agree (issue 8, item 5)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from afford.cli import cli
from afford.cli.common import run_guarded
from afford.compiler.affordance_graph import build_graph
from afford.compiler.emit import artefacts
from afford.compiler.supervisor_rules import compile_supervisor
from afford.constraints import Funnel, Region, from_spec
from afford.constraints.fixture_bounds import MAX_COORDINATE, MAX_LENGTH, MIN_LENGTH
from afford.errors import SceneError
from afford.scene.reader import loads_scene

CORPUS = sorted(Path("tests/hostile/scenes").glob("*.*"))
KITCHEN = Path("scenes/kitchen.yaml").read_text()


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: p.name)
def test_each_hostile_number_is_an_error_at_its_place(path: Path, capsys) -> None:
    m = re.match(r"# expect: (\d+):(\d+) (.+)", path.read_text().splitlines()[0])
    assert m, f"{path} has no '# expect: LINE:COL message' first line"
    code = run_guarded(cli, ["check", str(path)])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err
    assert f"{path}:{m[1]}:{m[2]}: " in err and m[3] in err, err


def _compile(text: str) -> dict:
    scene, _ = loads_scene(text, "n.yaml")
    graph = build_graph(scene)
    spec = compile_supervisor(graph, scene)
    files = artefacts(scene, graph, spec)  # every artefact is written (valid JSON, no NaN)
    return json.loads(files["supervisor.json"])


def _runtime_fixtures(spec: dict) -> list:
    return [from_spec(s["constraint"]) for s in spec["states"] if s.get("constraint")]


@pytest.mark.parametrize("radius", [MIN_LENGTH, 0.08, MAX_LENGTH])
@pytest.mark.parametrize("coordinate", [-MAX_COORDINATE, MAX_COORDINATE])
def test_what_compiles_at_the_bounds_the_run_time_accepts(radius: float, coordinate: float) -> None:
    text = KITCHEN.replace("radius: 0.08", f"radius: {radius!r}").replace(
        "position: [0.80, 0.25, -0.05]", f"position: [{coordinate!r}, 0.25, -0.05]").replace(
        "size: [0.12, 0.12, 0.08]", f"size: [{MIN_LENGTH!r}, {MAX_LENGTH!r}, 0.08]")
    spec = _compile(text)
    fixtures = _runtime_fixtures(spec)
    assert any(isinstance(f, Funnel) and f.radius == radius for f in fixtures)
    assert any(isinstance(f, Region) for f in fixtures)
    # and the spec check that `afford simulate` runs on a supervisor.json accepts it too
    from afford.spec.supervisor_spec import SupervisorSpec

    assert SupervisorSpec.from_dict(spec).initial == "FREE_MOTION"


@pytest.mark.parametrize("radius", ["1e-13", "5e-7", "1001", "1e308"])
def test_a_radius_the_run_time_refuses_does_not_compile(radius: str) -> None:
    with pytest.raises(SceneError, match=r"approach.radius must be between 1e-06 m and 1000 m"):
        loads_scene(KITCHEN.replace("radius: 0.08", f"radius: {radius}"), "n.yaml")
    with pytest.raises(ValueError, match="funnel radius must be between 1e-06 m and 1000 m"):
        Funnel.from_axis([0, 0, 0], [0, 0, 1], radius=float(radius))


def test_a_huge_axis_is_normalised_not_zeroed() -> None:
    spec = _compile(KITCHEN.replace("axis: [0, 0, 1], radius: 0.08", "axis: [1e308, 1e308, 0], radius: 0.08"))
    cover = next(s for s in spec["states"] if s.get("label") == "cover")
    assert cover["constraint"]["axis"] == pytest.approx([2 ** -0.5, 2 ** -0.5, 0.0])
    assert _runtime_fixtures(spec)


def test_a_tiny_axis_is_a_direction_too() -> None:
    spec = _compile(KITCHEN.replace("axis: [0, 0, 1], radius: 0.08", "axis: [0, 1e-300, 0], radius: 0.08"))
    cover = next(s for s in spec["states"] if s.get("label") == "cover")
    assert cover["constraint"]["axis"] == pytest.approx([0.0, 1.0, 0.0])


@pytest.mark.parametrize("scale", ["1e154", "1e-200", "1"])
def test_a_quaternion_of_any_size_gives_its_rotation_not_the_identity(scale: str) -> None:
    q = f"[{scale}, {scale}, {scale}, {scale}]"
    spec = _compile(KITCHEN.replace("rpy: [0, 0, 0]", f"quaternion: {q}"))
    lid = next(o for o in spec["objects"] if o["object"] == "lid")
    # (1, 1, 1, 1) / 2: a third of a turn about (1, 1, 1), which maps x -> y -> z -> x
    assert np.allclose(lid["rotation"], [[0, 0, 1], [1, 0, 0], [0, 1, 0]])


def test_a_zero_quaternion_is_still_an_error() -> None:
    with pytest.raises(SceneError, match="pose.quaternion has zero length"):
        loads_scene(KITCHEN.replace("rpy: [0, 0, 0]", "quaternion: [0, 0, 0, 0.0]"), "n.yaml")


@pytest.mark.parametrize(("written", "value"), [("5e-2", 0.05), ("1E-1", 0.1), ("+2.5e-2", 0.025), ("5.0e-2", 0.05)])
def test_yaml_exponents_without_a_dot_are_numbers(written: str, value: float) -> None:
    scene, _ = loads_scene(KITCHEN.replace("radius: 0.08", f"radius: {written}"), "n.yaml")
    pot = next(o for o in scene.objects if o.name == "pot")
    assert pot.slots[0].approach.radius == value


def test_a_quoted_exponent_is_still_a_string() -> None:
    with pytest.raises(SceneError, match="approach.radius must be a number; found '5e-2'"):
        loads_scene(KITCHEN.replace("radius: 0.08", "radius: '5e-2'"), "n.yaml")
