"""The scene's physics fields (`mass`, `fixed`, `physics.ground`): both front ends, writers, schema, errors."""

from __future__ import annotations

import pytest
import yaml

import afford

# the object in flow style: its fields are written `key: value, ` one after another
SCENE = "afford: 1\nscene: heavy\nunits: {length: cm}\n%s\nrobot: {name: baxter, actions: [grasp]}\n" \
        "objects:\n  - {name: lid, pose: {position: [70, 0, -5]}, %s slots: [grasp]}\n"
SHAPE = "shape: {kind: box, size: [3, 8, 8]}, "


def test_mass_fixed_and_ground_read_in_si_and_round_trip_through_both_syntaxes():
    text = SCENE % ("physics: {ground: -5}", SHAPE + "mass: 0.25,")
    scene, _ = afford.loads_scene(text, "s.yaml")
    assert scene.physics.ground == pytest.approx(-0.05)  # a length: the file's cm apply
    assert scene.objects[0].mass == 0.25 and not scene.objects[0].fixed
    for written, name in ((afford.to_afford(scene), "s.afford"), (afford.to_yaml(scene), "t.yaml")):
        again = afford.loads_scene(written, name)[0]
        assert again == scene and again.physics == scene.physics
    fixed = afford.loads_scene(SCENE % ("", SHAPE + "fixed: true,"), "s.yaml")[0]
    assert fixed.objects[0].fixed and fixed.physics is None
    assert "  fixed\n" in afford.to_afford(fixed)
    assert afford.loads_scene(afford.to_afford(fixed), "f.afford")[0] == fixed
    import jsonschema

    jsonschema.validate(yaml.safe_load(text), afford.scene_schema())


def test_a_scene_without_physics_fields_compares_equal_to_before():
    scene = afford.loads_scene(SCENE % ("", SHAPE), "s.yaml")[0]
    assert scene.physics is None and scene.objects[0].mass is None and not scene.objects[0].fixed
    assert "mass" not in afford.to_yaml(scene) and "physics" not in afford.to_afford(scene)


@pytest.mark.parametrize("physics, fields, message", [
    ("", "mass: 0.2,", "'mass' is for the physics, which needs the object's shape"),
    ("", "fixed: true,", "'fixed' is for the physics, which needs the object's shape"),
    ("", SHAPE + "mass: 0,", "mass must be more than 0 and at most 1000 kg"),
    ("", SHAPE + "mass: 2 cm,", "mass is a plain number"),
    ("", SHAPE + "fixed: yes please,", "fixed must be true or false"),
    ("", SHAPE + "fixed: true, mass: 1,", "a fixed object does not move, so it takes no mass"),
    ("physics: {ground: 2 deg}", SHAPE, "physics.ground is a length"),
    ("physics: {gravity: 9.8}", SHAPE, "unknown field 'gravity' in physics"),
])
def test_a_bad_physics_field_is_refused_with_what_would_be_right(physics, fields, message):
    with pytest.raises(afford.SceneError) as e:
        afford.loads_scene(SCENE % (physics, fields), "s.yaml")
    assert any(message in str(d) for d in e.value.diagnostics), [str(d) for d in e.value.diagnostics]


def test_the_dsl_reads_mass_fixed_and_physics():
    text = """afford 1
scene s
units length cm
physics ground -5
robot baxter { actions [grasp] }
object lid at (70, 0, -5) { shape cylinder radius 2 height 10 mass 0.2 slot grasp }
object tray at (60, 20, -5) { shape box size (20, 20, 1) fixed }
"""
    scene = afford.loads_scene(text, "s.afford")[0]
    assert scene.physics.ground == pytest.approx(-0.05)
    assert [(o.mass, o.fixed) for o in scene.objects] == [(0.2, False), (None, True)]
