"""The validated model -> scene text: `to_afford` (the DSL) and `to_yaml`, for `afford fmt`.

Both writers are deterministic and lossless: the text re-reads to a model equal to the one
written. They write the scene's own units (its `units:`, cm or deg as the author wrote them;
the model holds SI values and the units named), falling back to metres and radians in the
rare case a value has no exact decimal in those units; floats by `repr` so they round-trip exactly, and only what differs from the defaults, except
that a slot with an all-default funnel stays `approach` (it differs from a bare slot).
Names are data: each is checked to be an identifier before it is written, so no name can
change the structure of the text.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable
from contextvars import ContextVar
from typing import Any, cast

import yaml

from afford.scene.fields import ANGLE_UNITS, LENGTH_UNITS, URDF_NAME
from afford.scene.limits import MAX_NAME_LENGTH
from afford.scene.model import (
    DEFAULT_AXIS,
    DEFAULT_DEPTH,
    DEFAULT_POINT,
    DEFAULT_RADIUS,
    Pose,
    Robot,
    Scene,
    SceneObject,
    Shape,
    Slot,
)
from afford.scene.model import Funnel as FunnelSpec

_IDENT = re.compile(r"[A-Za-z][A-Za-z0-9_]{0,63}\Z")
_INDENT = "  "


def _name(value: object) -> str:
    """The name itself, after checking it cannot be read as anything but one name."""
    if not isinstance(value, str) or not _IDENT.match(value):
        raise ValueError(f"not an identifier, cannot be written: {value!r}")
    return value


LENGTH, ANGLE = "length", "angle"
# (length, angle) scales of the text being written: file units per SI unit (cm: 100)
_SCALES: ContextVar[tuple[tuple[str, float], ...]] = ContextVar("_SCALES", default=((LENGTH, 1.0), (ANGLE, 1.0)))
_FUNNEL_DIMENSION = {"point": LENGTH, "radius": LENGTH, "depth": LENGTH, "axis": None}


def _in_units(x: float, dimension: str | None) -> float:
    """An SI value in the units being written: the shortest decimal that reads back to it."""
    scale = dict(_SCALES.get())[dimension] if dimension else 1.0
    if scale == 1.0:
        return x
    for digits in range(16):
        v = round(x * scale, digits)
        if v / scale == x:
            return v
    return x * scale  # no exact decimal: the re-read check falls back to SI


def _number(x: float) -> int | float:
    """An int for integral values (easier to read, re-reads equal), else the float itself."""
    x = float(x)
    if x.is_integer() and abs(x) < 1e15:
        return int(x)  # -0.0 becomes 0, which compares equal
    return x


def _num(x: float, dimension: str | None = None) -> str:
    return repr(_number(_in_units(x, dimension)))


def _vec(v: Iterable[float], dimension: str | None = None) -> str:
    return "(" + ", ".join(_num(x, dimension) for x in v) + ")"


def _labels(labels: Iterable[str]) -> str:
    return "[" + ", ".join(_name(s) for s in labels) + "]"


def _funnel_fields(f: FunnelSpec) -> list[tuple[str, float | tuple[float, ...]]]:
    """The funnel's (field, value) pairs that differ from the defaults, in format order."""
    out: list[tuple[str, float | tuple[float, ...]]] = []
    if tuple(f.point) != DEFAULT_POINT:
        out.append(("point", f.point))
    if tuple(f.axis) != DEFAULT_AXIS:
        out.append(("axis", f.axis))
    if f.radius != DEFAULT_RADIUS:
        out.append(("radius", f.radius))
    if f.depth != DEFAULT_DEPTH:
        out.append(("depth", f.depth))
    return out


# -- the DSL -----------------------------------------------------------------------------


def _slot_line(slot: Slot) -> str:
    text = f"slot {_name(slot.label)}"
    if slot.region is not None:
        text += f" region center {_vec(slot.region.center, LENGTH)} size {_vec(slot.region.size, LENGTH)}"
    elif slot.approach is not None:
        text += " approach"
        for key, value in _funnel_fields(slot.approach):
            dim = _FUNNEL_DIMENSION[key]
            text += f" {key} {_vec(value, dim) if isinstance(value, tuple) else _num(value, dim)}"
    if slot.becomes is not None:
        text += f" becomes {_name(slot.becomes)}"
    return text


def _body_lines(actions: Iterable[str], slots: Iterable[Slot]) -> list[str]:
    lines = [f"actions {_labels(actions)}"] if actions else []
    return lines + [_slot_line(s) for s in slots]


def _pose_text(pose: Pose) -> str:
    if pose == Pose():
        return ""
    text = f" at {_vec(pose.position, LENGTH)}"
    if pose.rpy is not None:
        text += f" rpy {_vec(pose.rpy, ANGLE)}"
    if pose.quaternion is not None:
        text += f" quaternion {_vec(pose.quaternion)}"
    return text


def _object_dsl(obj: SceneObject) -> list[str]:
    lines = _body_lines(obj.actions, obj.slots)
    if obj.states:
        lines.append(f"initial {_name(obj.initial)}")
        for state in obj.states:
            inner = _body_lines(state.actions, state.slots)
            head = f"state {_name(state.name)}"
            if len(inner) <= 1:
                lines.append(f"{head} {{ {inner[0]} }}" if inner else f"{head} {{}}")
            else:
                lines += [f"{head} {{"] + [_INDENT + line for line in inner] + ["}"]
    if obj.shape is not None:
        lines[0:0] = [_shape_dsl(obj.shape)] + ([f"mass {_num(obj.mass)}"] if obj.mass is not None else []) \
            + (["fixed"] if obj.fixed else [])
    head = f"object {_name(obj.name)}{_pose_text(obj.pose)}"
    if not lines:
        return [f"{head} {{}}"]
    return [f"{head} {{"] + [_INDENT + line for line in lines] + ["}"]


def _shape_fields(shape: Shape) -> list[tuple[str, object]]:
    """The shape's fields that differ from their defaults, in the format's order."""
    out: list[tuple[str, object]] = []
    if shape.size is not None:
        out.append(("size", shape.size))
    for key in ("radius", "height"):
        if getattr(shape, key) is not None:
            out.append((key, getattr(shape, key)))
    if shape.file is not None:
        out.append(("file", shape.file))
    if shape.scale != 1.0:
        out.append(("scale", shape.scale))
    if tuple(shape.offset) != (0.0, 0.0, 0.0):
        out.append(("offset", shape.offset))
    return out


def _shape_dsl(shape: Shape) -> str:
    parts = [f"shape {shape.kind}"]
    for key, v in _shape_fields(shape):
        if key == "file":
            parts.append(f'file "{v}"')
        elif isinstance(v, tuple):
            parts.append(f"{key} {_vec(v, LENGTH)}")  # size, offset
        else:
            parts.append(f"{key} {_num(cast(float, v), None if key == 'scale' else LENGTH)}")  # radius, height, scale
    return " ".join(parts)


def _robot_model(robot: Robot) -> list[tuple[str, Any]]:
    """The robot's fields besides name, actions and contact that differ from the defaults, in order."""
    out: list[tuple[str, Any]] = []
    if robot.arm not in ("left", ""):
        out.append(("arm", _name(robot.arm)))
    if robot.urdf is not None:
        if not isinstance(robot.urdf, str) or any(ord(c) < 32 or c in '"\\' for c in robot.urdf):
            raise ValueError(f"not a file name that can be written: {robot.urdf!r}")
        out.append(("urdf", robot.urdf))
        out.append(("tool", _urdf_name(robot.tool)))
        if robot.joints is not None:
            out.append(("joints", [_urdf_name(j) for j in robot.joints]))
        if any(robot.tool_offset):
            out.append(("tool_offset", robot.tool_offset))
    return out


def _urdf_name(value: object) -> str:
    if not isinstance(value, str) or not URDF_NAME.match(value) or len(value) > MAX_NAME_LENGTH:
        raise ValueError(f"not a URDF name that can be written: {value!r}")
    return value


def to_afford(scene: Scene) -> str:
    """The scene in the textual DSL (`*.afford`), in the scene's units."""
    return _in_scene_units(scene, _afford_text, "x.afford")


def _afford_text(scene: Scene, units: dict[str, str]) -> str:
    robot = scene.robot
    model = ""
    for key, v in _robot_model(robot):
        text = f'"{v}"' if key == "urdf" else _vec(v) if key == "tool_offset" else \
            "[" + ", ".join(v) + "]" if key == "joints" else v
        model += f"{key} {text}  "
    contact = f"  contact {_labels(robot.contact)}" if robot.contact else ""
    lines = [f"afford {int(scene.version)}", f"scene {_name(scene.name)}"]
    if units:
        lines.append("units " + ", ".join(f"{k} {v}" for k, v in units.items()))
    if scene.physics is not None:
        lines += ["", f"physics ground {_num(scene.physics.ground, 'length')}"]
    lines += ["", f"robot {_name(robot.name)} {{ {model}actions {_labels(robot.actions)}{contact} }}"]
    for obj in scene.objects:
        lines.append("")
        lines += _object_dsl(obj)
    return "\n".join(lines) + "\n"


def _in_scene_units(scene: Scene, write: Callable[[Scene, dict[str, str]], str], name: str) -> str:
    """`write(scene, units)` in the scene's own units when they re-read to an equal scene, else in SI."""
    units = {k: v for k, v in ((LENGTH, scene.length_unit), (ANGLE, scene.angle_unit)) if v not in ("m", "rad")}
    if units:
        token = _SCALES.set(((LENGTH, LENGTH_UNITS[scene.length_unit]), (ANGLE, ANGLE_UNITS[scene.angle_unit])))
        try:
            text = write(scene, units)
        finally:
            _SCALES.reset(token)
        from afford.scene.reader import loads_scene

        if loads_scene(text, name)[0] == scene:
            return text
    return write(scene, {})


# -- YAML --------------------------------------------------------------------------------


class _FlowList(list[Any]):
    """A list written inline: `[0.8, 0.25, -0.05]`."""


class _FlowMap(dict[str, Any]):
    """A mapping written inline: `{position: [0, 0, 1]}`."""


class _Dumper(yaml.SafeDumper):
    """Safe dumper that indents block lists under their key, as SCENE-FORMAT.md does."""

    def increase_indent(self, flow: bool = False, indentless: bool = False) -> None:
        return super().increase_indent(flow, False)


_Dumper.add_representer(
    _FlowList, lambda d, v: d.represent_sequence("tag:yaml.org,2002:seq", list(v), flow_style=True)
)
_Dumper.add_representer(
    _FlowMap, lambda d, v: d.represent_mapping("tag:yaml.org,2002:map", dict(v), flow_style=True)
)


def _fvec(v: Iterable[float], dimension: str | None = None) -> _FlowList:
    return _FlowList(_number(_in_units(x, dimension)) for x in v)


def _slot_yaml(slot: Slot) -> dict[str, Any] | str:
    out: dict[str, Any] = {"name": _name(slot.label)}
    if slot.region is not None:
        out["region"] = _FlowMap(center=_fvec(slot.region.center, LENGTH), size=_fvec(slot.region.size, LENGTH))
    elif slot.approach is not None:
        out["approach"] = _FlowMap({k: (_fvec(v, _FUNNEL_DIMENSION[k]) if isinstance(v, tuple)
                                        else _number(_in_units(v, _FUNNEL_DIMENSION[k])))
                                    for k, v in _funnel_fields(slot.approach)})
    if slot.becomes is not None:
        out["becomes"] = _name(slot.becomes)
    return out if len(out) > 1 else _name(slot.label)


def _facet_yaml(actions: Iterable[str], slots: Iterable[Slot]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    if actions:
        out["actions"] = _FlowList(_name(a) for a in actions)
    if slots:
        items = [_slot_yaml(s) for s in slots]
        out["slots"] = _FlowList(items) if all(isinstance(i, str) for i in items) else items
    return out


def _inline_if_simple(fields: dict[str, Any]) -> dict[str, Any]:
    """A state's fields inline (`closed: {slots: [unlock]}`) unless a slot needs a block."""
    return _FlowMap(fields) if all(isinstance(v, _FlowList) for v in fields.values()) else fields


def _object_yaml(obj: SceneObject) -> dict[str, Any]:
    out: dict[str, Any] = {"name": _name(obj.name)}
    if obj.pose != Pose():
        pose = _FlowMap(position=_fvec(obj.pose.position, LENGTH))
        if obj.pose.rpy is not None:
            pose["rpy"] = _fvec(obj.pose.rpy, ANGLE)
        if obj.pose.quaternion is not None:
            pose["quaternion"] = _fvec(obj.pose.quaternion)
        out["pose"] = pose
    if obj.shape is not None:
        shape = _FlowMap(kind=obj.shape.kind)
        for key, v in _shape_fields(obj.shape):
            dim = None if key == "scale" else LENGTH
            shape[key] = _fvec(v, dim) if isinstance(v, tuple) else (_number(_in_units(cast(float, v), dim))
                                                                     if key != "file" else v)
        out["shape"] = shape
    if obj.mass is not None:
        out["mass"] = _number(obj.mass)
    if obj.fixed:
        out["fixed"] = True
    out.update(_facet_yaml(obj.actions, obj.slots))
    if obj.states:
        out["initial"] = _name(obj.initial)
        out["states"] = {_name(s.name): _inline_if_simple(_facet_yaml(s.actions, s.slots)) for s in obj.states}
    return out


def to_yaml(scene: Scene) -> str:
    """The scene as plain block YAML, in the key order of SCENE-FORMAT.md's example, in the
    scene's units."""
    return _in_scene_units(scene, _yaml_text, "x.yaml")


def _yaml_text(scene: Scene, units: dict[str, str]) -> str:
    robot: dict[str, Any] = {"name": _name(scene.robot.name)}
    for key, v in _robot_model(scene.robot):
        robot[key] = _fvec(v) if key == "tool_offset" else _FlowList(v) if key == "joints" else v
    robot["actions"] = _FlowList(_name(a) for a in scene.robot.actions)
    if scene.robot.contact:
        robot["contact"] = _FlowList(_name(a) for a in scene.robot.contact)
    doc: dict[str, Any] = {"afford": int(scene.version), "scene": _name(scene.name)}
    if units:
        doc["units"] = _FlowMap(units)
    if scene.physics is not None:
        doc["physics"] = _FlowMap(ground=_number(_in_units(scene.physics.ground, "length")))
    doc.update(robot=robot, objects=[_object_yaml(o) for o in scene.objects])
    return yaml.dump(doc, Dumper=_Dumper, sort_keys=False, default_flow_style=False, allow_unicode=False, width=100)
