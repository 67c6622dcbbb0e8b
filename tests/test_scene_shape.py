"""The scene's optional `shape` field: both front ends, the writers, the schema, the errors."""

from __future__ import annotations

import pytest
import yaml

import afford

SCENE = """afford: 1
scene: shaped
units: {length: cm}
robot: {name: baxter, actions: [grasp]}
objects:
  - name: pot
    pose: {position: [80, 25, -5]}
    shape: %s
    slots: [grasp]
"""

GOOD = {
    "{kind: cylinder, radius: 9, height: 12, offset: [0, 0, 6]}":
        {"kind": "cylinder", "radius": 0.09, "height": 0.12, "offset": (0.0, 0.0, 0.06)},
    "{kind: box, size: [10, 20, 30]}": {"kind": "box", "size": (0.1, 0.2, 0.3)},
    "{kind: sphere, radius: 5}": {"kind": "sphere", "radius": 0.05},
    "{kind: mesh, file: meshes/pot.stl, scale: 0.001}": {"kind": "mesh", "file": "meshes/pot.stl",
                                                             "scale": 0.001},
}


@pytest.mark.parametrize("text", GOOD)
def test_a_shape_reads_in_metres_and_round_trips_through_both_syntaxes(text):
    scene, _ = afford.loads_scene(SCENE % text, "s.yaml")
    shape = scene.objects[0].shape
    for key, value in GOOD[text].items():
        got = getattr(shape, key)
        assert got == pytest.approx(value) if not isinstance(value, str) else got == value
    dsl = afford.to_afford(scene)
    assert dsl.count("shape ") == 1
    assert afford.loads_scene(dsl, "s.afford")[0] == scene
    assert afford.loads_scene(afford.to_yaml(scene), "t.yaml")[0] == scene
    import jsonschema

    jsonschema.validate(yaml.safe_load(SCENE % text), afford.scene_schema())


@pytest.mark.parametrize("text, message", [
    ("{kind: box}", "s.yaml:8:19: object 'pot': a box shape needs 'size'"),
    ("{kind: cone, radius: 1}", "shape.kind must be one of box, cylinder, sphere, mesh"),
    ("{kind: sphere, radius: 5, height: 2}", "a sphere shape has no 'height'"),
    ("{kind: sphere, radius: -5}", "shape.radius must be greater than 0"),
    ("{kind: mesh, file: ../../etc/passwd}", "must be a path inside the scene's folder"),
    ("{kind: mesh, file: /etc/passwd}", "must be a path inside the scene's folder"),
    ("{kind: box, size: [1, 1]}", "shape.size"),
    ("{radius: 5}", "shape"),
])
def test_a_bad_shape_is_refused_where_it_is_written(text, message):
    with pytest.raises(afford.SceneError) as e:
        afford.loads_scene(SCENE % text, "s.yaml")
    assert any(message in str(d) for d in e.value.diagnostics), [str(d) for d in e.value.diagnostics]


def test_the_dsl_writes_a_shape_in_its_own_syntax():
    text = """afford 1
scene s
robot baxter { actions [grasp] }
object pot at (0.8, 0.25, -0.05) {
  shape cylinder radius 9 cm height 0.12 offset (0, 0, 0.06)
  slot grasp
}
object cup { shape mesh file "cup.obj" }
"""
    scene, _ = afford.loads_scene(text, "s.afford")
    assert scene.objects[0].shape.radius == pytest.approx(0.09)
    assert scene.objects[1].shape.file == "cup.obj"
    assert 'shape mesh file "cup.obj"' in afford.to_afford(scene)
