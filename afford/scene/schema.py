"""The JSON Schema of scene format 1, for editors; afford's own validator stays the authority."""

from __future__ import annotations

from typing import Any

from afford.robots import known_robots

IDENT = {"type": "string", "pattern": "^[A-Za-z][A-Za-z0-9_]*$", "maxLength": 64}
NUMBER = {"oneOf": [{"type": "number"}, {"type": "string", "pattern": r"^\s*-?[0-9.eE+-]+\s*(m|cm|mm|rad|deg)\s*$"}]}


def _vec(n: int, description: str) -> dict[str, Any]:
    return {"type": "array", "items": NUMBER, "minItems": n, "maxItems": n, "description": description}


LABELS = {"type": "array", "items": IDENT, "description": "affordance labels"}
URDF_NAME = {"type": "string", "pattern": "^[A-Za-z_][A-Za-z0-9_-]*$", "maxLength": 64}
APPROACH = {
    "type": ["object", "null"],
    "description": "an approach funnel (virtual fixture) in the object frame",
    "additionalProperties": False,
    "properties": {
        "point": _vec(3, "the preferred grasp or contact point; default [0, 0, 0]"),
        "axis": _vec(3, "approach direction, from the point towards the gripper; default [0, 0, 1]"),
        "radius": {**NUMBER, "description": "lateral half-width; default 0.10 m"},
        "depth": {**NUMBER, "description": "extent along the axis; default 0.40 m"},
    },
}
REGION = {
    "type": "object",
    "description": "a rigid interaction region (a box) in the object frame",
    "additionalProperties": False,
    "required": ["center", "size"],
    "properties": {"center": _vec(3, "box centre"), "size": _vec(3, "box sizes, all > 0")},
}
SLOT = {
    "oneOf": [
        IDENT,
        {
            "type": "object",
            "additionalProperties": False,
            "required": ["name"],
            "properties": {
                "name": IDENT, "approach": APPROACH, "region": REGION,
                "becomes": {**IDENT, "description": "the state this slot's object is in once the action on this "
                                                   "slot is done (one of the object's states; only on a stateful object)"},
            },
            "not": {"required": ["approach", "region"]},
        },
    ]
}
SLOTS = {"type": "array", "items": SLOT, "description": "what can be done to this object"}
POSE = {
    "type": "object",
    "additionalProperties": False,
    "properties": {
        "position": _vec(3, "object frame origin in the robot base frame"),
        "rpy": _vec(3, "roll, pitch, yaw"),
        "quaternion": _vec(4, "x, y, z, w"),
    },
    "not": {"required": ["rpy", "quaternion"]},
}
SHAPE = {
    "type": "object",
    "description": "how the object looks (drawn by afford view), in the object frame",
    "additionalProperties": False,
    "required": ["kind"],
    "properties": {
        "kind": {"enum": ["box", "cylinder", "sphere", "mesh"]},
        "size": _vec(3, "box: full edge lengths, all > 0"),
        "radius": {**NUMBER, "description": "cylinder or sphere radius, > 0"},
        "height": {**NUMBER, "description": "cylinder height along the object's z, > 0"},
        "file": {"type": "string", "maxLength": 255,
                 "description": "mesh: a file relative to the scene file (STL, OBJ, PLY, GLB, DAE)"},
        "scale": {"type": "number", "exclusiveMinimum": 0, "description": "mesh: scale; default 1"},
        "offset": _vec(3, "the shape's centre in the object frame; default [0, 0, 0]"),
    },
}
STATE = {
    "type": ["object", "null"],
    "additionalProperties": False,
    "properties": {"actions": LABELS, "slots": SLOTS},
}
OBJECT = {
    "type": "object",
    "additionalProperties": False,
    "required": ["name"],
    "properties": {
        "name": IDENT,
        "pose": POSE,
        "actions": LABELS,
        "slots": SLOTS,
        "states": {"type": "object", "minProperties": 1, "propertyNames": IDENT, "additionalProperties": STATE},
        "initial": IDENT,
        "shape": SHAPE,
        "mass": {"type": "number", "exclusiveMinimum": 0, "maximum": 1000,
                 "description": "physics: the object's mass [kg]; default from a density of 500 kg/m³"},
        "fixed": {"type": "boolean", "description": "physics: the object does not move (a tray, a table)"},
    },
    "dependentRequired": {"states": ["initial"], "initial": ["states"], "mass": ["shape"], "fixed": ["shape"]},
}


def scene_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of scene files, format 1."""
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "afford-scene-1",
        "title": "afford scene, format 1",
        "type": "object",
        "additionalProperties": False,
        "required": ["afford", "scene", "robot", "objects"],
        "properties": {
            "afford": {"const": 1, "description": "format version"},
            "scene": IDENT,
            "units": {
                "type": "object",
                "additionalProperties": False,
                "properties": {"length": {"enum": ["m", "cm", "mm"]}, "angle": {"enum": ["rad", "deg"]}},
            },
            "physics": {
                "type": "object",
                "additionalProperties": False,
                "description": "the world of afford simulate --physics",
                "properties": {"ground": {**NUMBER, "description": "the ground plane's height in the robot "
                                                                  "base frame; default 0"}},
            },
            "robot": {
                "type": "object",
                "additionalProperties": False,
                "required": ["actions"],
                "anyOf": [{"required": ["name"]}, {"required": ["urdf", "tool"]}],
                "properties": {
                    "name": {**IDENT, "description": "a known robot (" + ", ".join(known_robots()) + "), or any name "
                                                     "for a robot given by its URDF"},
                    "arm": {"enum": ["left", "right"], "description": "the arm of a two-armed robot"},
                    "urdf": {"type": "string", "maxLength": 255,
                             "description": "any other serial arm: its URDF, relative to the scene file"},
                    "tool": {**URDF_NAME, "description": "with urdf: the tool's link or frame"},
                    "joints": {"type": "array", "items": URDF_NAME, "minItems": 1, "maxItems": 32,
                               "description": "with urdf: the arm's joints, base to tool (default: all before the tool)"},
                    "tool_offset": _vec(3, "with urdf: the tool point in the tool frame; default [0, 0, 0]"),
                    "actions": {**LABELS, "minItems": 1},
                    "contact": {**LABELS, "description": "robot actions that touch the object without carrying it "
                                                         "(press, push, pull); each is also in actions. ACTION(X) ends "
                                                         "when the gripper dwells at the slot point; no FREE_MOTION(X)"},
                },
            },
            "objects": {"type": ["array", "null"], "items": OBJECT},
        },
    }
