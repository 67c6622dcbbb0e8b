"""The spanned tree -> the validated scene model, with every problem reported at once.

This module reads the root (format version, scene name, units) and hands each part to its
reader: afford.scene.validate_robot, validate_object (with validate_pose, validate_shape,
validate_slot). Every reader records its problems in one `Reader` and goes on.
"""

from __future__ import annotations

from afford.errors import Diagnostic, SceneError
from afford.scene.fields import ANGLE_UNITS, LENGTH_UNITS, Reader, describe
from afford.scene.limits import MAX_EDGES
from afford.scene.model import PhysicsSettings, Scene
from afford.scene.spanned_tree import Node

# The readers' field lists and bounds, importable from here as before the split.
from afford.scene.validate_object import OBJECT_FIELDS, STATE_FIELDS, read_objects
from afford.scene.validate_pose import POSE_FIELDS
from afford.scene.validate_robot import KNOWN_ROBOTS, ROBOT_FIELDS, read_robot
from afford.scene.validate_shape import MAX_SHAPE_FILE, SHAPE_FIELDS, SHAPE_NEEDS
from afford.scene.validate_slot import APPROACH_FIELDS, REGION_FIELDS, SLOT_FIELDS, unit_vector

__all__ = ["APPROACH_FIELDS", "FORMAT_VERSION", "KNOWN_ROBOTS", "MAX_SHAPE_FILE", "OBJECT_FIELDS",
           "POSE_FIELDS", "REGION_FIELDS", "ROBOT_FIELDS", "ROOT_FIELDS", "SHAPE_FIELDS", "SHAPE_NEEDS",
           "SLOT_FIELDS", "STATE_FIELDS", "build_scene", "unit_vector"]

FORMAT_VERSION = 1
ROOT_FIELDS = ("afford", "scene", "units", "physics", "robot", "objects")


def build_scene(tree: Node, source: str, sha256: str | None = None,
                max_edges: int = MAX_EDGES) -> tuple[Scene, list[Diagnostic]]:
    """Validate a spanned tree into a Scene; raise SceneError listing every problem.

    Returns the scene and its warnings (labels no slot accepts, edges from objects the robot
    cannot hold, unknown robot models, afford.compiler.likely_mistakes). A scene that expands into more than `max_edges`
    affordance edges is a SceneError (see afford.scene.limits.MAX_EDGES).
    """
    r = Reader()
    scene = _read_scene(r, tree, source, sha256)
    diagnostics = sorted(r.diagnostics, key=_order)
    if scene is None:
        raise SceneError(diagnostics)
    from afford.compiler.affordance_graph import graph_warnings
    from afford.compiler.likely_mistakes import likely_mistakes

    warnings = diagnostics + graph_warnings(scene, max_edges) + likely_mistakes(scene)
    return scene, warnings


def _read_scene(r: Reader, root: Node, source: str, sha256: str | None) -> Scene | None:
    f = r.fields(root, "the scene", ROOT_FIELDS, ("afford", "scene", "robot", "objects"))
    if f is None:
        return None
    version = None
    if "afford" in f:
        v = f["afford"].value if f["afford"].kind == "scalar" else None
        if not isinstance(v, int) or isinstance(v, bool) or v != FORMAT_VERSION:  # 1.0 and 1e0 are not 1
            r.error(f["afford"].span, f"'afford' is the format version and must be {FORMAT_VERSION}; found {describe(f['afford'])}")
        else:
            version = v
    units = _read_units(r, f["units"]) if "units" in f else {}
    name = r.identifier(f["scene"], "the scene name") if "scene" in f else None
    robot = read_robot(r, f["robot"]) if "robot" in f else None
    objects = read_objects(r, f["objects"], robot) if "objects" in f else None
    physics = _read_physics(r, f["physics"]) if "physics" in f else None
    if any(d.severity == "error" for d in r.diagnostics):
        return None
    assert name is not None and robot is not None and objects is not None and version is not None
    return Scene(name=name, robot=robot, objects=tuple(objects), version=version, source=source, sha256=sha256,
                 physics=physics, **units)


def _read_physics(r: Reader, node: Node) -> PhysicsSettings | None:
    """`physics: {ground: Z}`: the ground plane's height in the robot base frame (a length)."""
    f = r.fields(node, "physics", ("ground",))
    if f is None:
        return None
    ground = r.number(f["ground"], "physics.ground", "length") if "ground" in f else 0.0
    return None if ground is None else PhysicsSettings(ground=ground)


def _read_units(r: Reader, node: Node) -> dict[str, str]:
    """`units: {length, angle}`: the scales plain numbers of the file are read in; returns the
    units named (Scene's length_unit, angle_unit)."""
    f = r.fields(node, "units", ("length", "angle"))
    named: dict[str, str] = {}
    if not f:
        return named
    if "length" in f:
        unit = r.choice(f["length"], "units.length", tuple(LENGTH_UNITS))
        if unit:
            r.length_scale = LENGTH_UNITS[unit]
            named["length_unit"] = unit
    if "angle" in f:
        unit = r.choice(f["angle"], "units.angle", tuple(ANGLE_UNITS))
        if unit:
            r.angle_scale = ANGLE_UNITS[unit]
            named["angle_unit"] = unit
    return named


def _order(d: Diagnostic) -> tuple[int, int, int]:
    s = d.span
    return (0, s.line, s.col) if s else (1, 0, 0)
