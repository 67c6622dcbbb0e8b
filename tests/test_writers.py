"""The writers behind `afford fmt`: model -> DSL / YAML text that re-reads to an equal model."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from strategies import scenes

from afford.scene.model import Funnel, Pose, Robot, Scene, SceneObject, Slot
from afford.scene.reader import load_scene, loads_scene
from afford.scene.writers import to_afford, to_yaml

SCENES = Path(__file__).resolve().parent.parent / "scenes"
# lab.yaml has an approach axis that the validator's normalisation moves by one ulp when
# applied twice, so no text can re-read to it exactly (reported; see strategies._unit_axis).
ROUND_TRIP_FILES = sorted(p.name for p in (Path(__file__).parent.parent / "scenes").iterdir() if p.suffix in (".yaml", ".afford"))
WRITERS = {"afford": (to_afford, "x.afford"), "yaml": (to_yaml, "x.yaml")}


def reread(scene: Scene, kind: str) -> Scene:
    write, name = WRITERS[kind]
    return loads_scene(write(scene), name)[0]


@pytest.mark.parametrize("kind", WRITERS)
@pytest.mark.parametrize("filename", ROUND_TRIP_FILES)
def test_project_scenes_round_trip(filename, kind):
    scene = load_scene(SCENES / filename)
    assert reread(scene, kind) == scene


@pytest.mark.parametrize("kind", WRITERS)
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scene=scenes())
def test_random_scenes_round_trip(kind, scene):
    again = reread(scene, kind)
    assert again == scene
    # Normal form: writing the re-read scene gives the same bytes.
    assert WRITERS[kind][0](again) == WRITERS[kind][0](scene)


@pytest.mark.slow
@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scene=scenes(max_objects=8))
def test_many_random_scenes_round_trip_through_both(scene):
    assert reread(reread(scene, "afford"), "yaml") == scene


def test_dsl_and_yaml_convert_into_each_other():
    dsl = load_scene(SCENES / "workshop.afford")
    as_yaml = loads_scene(to_yaml(dsl), "w.yaml")[0]
    assert loads_scene(to_afford(as_yaml), "w.afford")[0] == dsl


def _scene(*objects: SceneObject, arm: str = "left") -> Scene:
    return Scene(name="s", robot=Robot("baxter", ("grasp",), arm=arm), objects=objects)


def test_only_what_differs_from_defaults_is_written():
    bare = _scene(SceneObject("pot", slots=(Slot("grasp"),)))
    dsl, yml = to_afford(bare), to_yaml(bare)
    for text in (dsl, yml):
        assert "approach" not in text and "pose" not in text and " at " not in text and "arm" not in text
    assert "slot grasp\n" in dsl and "slots: [grasp]" in yml
    # A default funnel written out is not a bare slot: it stays `approach` with no fields.
    funnel = _scene(SceneObject("pot", slots=(Slot("grasp", approach=Funnel()),)))
    assert "slot grasp approach\n" in to_afford(funnel) and "approach: {}" in to_yaml(funnel)
    assert reread(funnel, "afford") == funnel != bare
    assert "arm right" in to_afford(_scene(arm="right")) and "arm: right" in to_yaml(_scene(arm="right"))


def test_an_explicit_zero_rotation_is_kept():
    scene = _scene(SceneObject("pot", pose=Pose(rpy=(0.0, 0.0, 0.0))))
    assert "rpy (0, 0, 0)" in to_afford(scene)
    assert reread(scene, "afford").objects[0].pose.rpy == (0.0, 0.0, 0.0)
    assert reread(scene, "yaml").objects[0].pose.rpy == (0.0, 0.0, 0.0)


def test_floats_are_written_exactly():
    x = 0.1 + 0.2  # 0.30000000000000004
    scene = _scene(SceneObject("pot", pose=Pose(position=(x, -1e-300, 123456789.0))))
    assert "0.30000000000000004" in to_afford(scene)
    assert reread(scene, "afford") == scene and reread(scene, "yaml") == scene


def test_yaml_follows_the_format_key_order():
    doc = yaml.safe_load(to_yaml(load_scene(SCENES / "workshop.afford")))
    assert list(doc) == ["afford", "scene", "units", "robot", "objects"]
    assert list(doc["robot"]) == ["name", "actions"]
    assert list(doc["objects"][0]) == ["name", "pose", "actions", "slots"]
    assert list(doc["objects"][1]) == ["name", "pose", "initial", "states"]


def test_yaml_quotes_names_that_yaml_would_read_as_something_else():
    robot = Robot("null", ("on",), arm="", urdf="yes.urdf", tool="true")
    scene = Scene(name="yes", robot=robot, objects=(SceneObject("true", slots=(Slot("off"),)),))
    doc = yaml.safe_load(to_yaml(scene))
    assert doc["scene"] == "yes" and doc["robot"]["name"] == "null" and doc["robot"]["actions"] == ["on"]
    assert doc["robot"]["tool"] == "true"
    assert reread(scene, "yaml") == scene


@pytest.mark.parametrize("bad", ["a b", "x}", "obj\nobject evil {}", "", "9lives"])
@pytest.mark.parametrize("kind", WRITERS)
def test_a_name_that_is_not_an_identifier_is_refused(bad, kind):
    scene = _scene(SceneObject(bad))
    with pytest.raises(ValueError):
        WRITERS[kind][0](scene)


def test_output_is_deterministic():
    scene = load_scene(SCENES / "locks.yaml")
    assert to_afford(scene) == to_afford(load_scene(SCENES / "locks.yaml"))
    assert to_yaml(scene) == to_yaml(scene)


@pytest.mark.parametrize("name", ["workshop.afford", "drawer.yaml", "kitchen.yaml"])
@pytest.mark.parametrize("kind", WRITERS)
def test_the_scene_is_written_in_its_authors_units(name, kind):
    scene = load_scene(SCENES / name)
    text = WRITERS[kind][0](scene)
    again = loads_scene(text, WRITERS[kind][1])[0]
    assert again == scene and (again.length_unit, again.angle_unit) == (scene.length_unit, scene.angle_unit)
    if name == "workshop.afford":  # cm and deg: the numbers the author wrote
        assert ("at (70, 20, -5) rpy (0, 0, 30)" if kind == "afford" else "position: [70, 20, -5], rpy: [0, 0, 30]") in text
    if name == "kitchen.yaml":
        assert "units" not in text


def test_a_value_with_no_exact_decimal_in_the_scenes_units_falls_back_to_si():
    import dataclasses

    x = 1.2873705663031778  # no float v has v / 100 == x: it cannot be written in cm
    assert not any(round(x * 100, d) / 100 == x for d in range(17))
    scene = dataclasses.replace(_scene(SceneObject("cup", pose=Pose(position=(x, 0.0, 0.0)))), length_unit="cm")
    for write, filename in WRITERS.values():
        text = write(scene)
        assert loads_scene(text, filename)[0] == scene and "units" not in text and repr(x) in text
