"""The spanned tree -> the validated scene model, with every problem reported at once."""

from __future__ import annotations

import math

from afford.errors import Diagnostic, SceneError, Span
from afford.scene.fields import ANGLE_UNITS, LENGTH_UNITS, Reader, describe, suggest
from afford.scene.model import (
    DEFAULT_AXIS,
    DEFAULT_DEPTH,
    DEFAULT_POINT,
    DEFAULT_RADIUS,
    Funnel,
    ObjectState,
    Pose,
    Region,
    Robot,
    Scene,
    SceneObject,
    Slot,
)
from afford.scene.spanned_tree import Node

FORMAT_VERSION = 1
ROOT_FIELDS = ("afford", "scene", "units", "robot", "objects")
ROBOT_FIELDS = ("name", "arm", "actions")
OBJECT_FIELDS = ("name", "pose", "actions", "slots", "states", "initial")
POSE_FIELDS = ("position", "rpy", "quaternion")
SLOT_FIELDS = ("name", "approach", "region")
APPROACH_FIELDS = ("point", "axis", "radius", "depth")
REGION_FIELDS = ("center", "size")
STATE_FIELDS = ("actions", "slots")
KNOWN_ROBOTS = ("baxter",)


class _SceneBuilder:
    def __init__(self) -> None:
        self.r = Reader()

    # -- the root -------------------------------------------------------------------------

    def scene(self, root: Node, source: str, sha256: str | None) -> Scene | None:
        r = self.r
        f = r.fields(root, "the scene", ROOT_FIELDS, ("afford", "scene", "robot", "objects"))
        if f is None:
            return None
        version = None
        if "afford" in f:
            v = f["afford"].value if f["afford"].kind == "scalar" else None
            if v != FORMAT_VERSION or isinstance(v, bool):
                r.error(f["afford"].span, f"'afford' is the format version and must be {FORMAT_VERSION}; found {describe(f['afford'])}")
            else:
                version = v
        if "units" in f:
            self.units(f["units"])
        name = r.identifier(f["scene"], "the scene name") if "scene" in f else None
        robot = self.robot(f["robot"]) if "robot" in f else None
        objects = self.objects(f["objects"], robot) if "objects" in f else None
        if any(d.severity == "error" for d in r.diagnostics):
            return None
        assert name is not None and robot is not None and objects is not None and version is not None
        return Scene(name=name, robot=robot, objects=tuple(objects), version=version, source=source, sha256=sha256)

    def units(self, node: Node) -> None:
        f = self.r.fields(node, "units", ("length", "angle"))
        if not f:
            return
        if "length" in f:
            unit = self.r.choice(f["length"], "units.length", tuple(LENGTH_UNITS))
            if unit:
                self.r.length_scale = LENGTH_UNITS[unit]
        if "angle" in f:
            unit = self.r.choice(f["angle"], "units.angle", tuple(ANGLE_UNITS))
            if unit:
                self.r.angle_scale = ANGLE_UNITS[unit]

    def robot(self, node: Node) -> Robot | None:
        r = self.r
        f = r.fields(node, "robot", ROBOT_FIELDS, ("name", "actions"))
        if f is None:
            return None
        name = r.identifier(f["name"], "robot.name") if "name" in f else None
        if name is not None and name not in KNOWN_ROBOTS:
            r.warn(f["name"].span, f"robot '{name}' has no kinematic model in afford: compiling works, the run time needs {', '.join(KNOWN_ROBOTS)}")
        arm = r.choice(f["arm"], "robot.arm", ("left", "right")) if "arm" in f else "left"
        actions = self.label_list(f["actions"], "robot.actions") if "actions" in f else None
        if actions is not None and not actions and "actions" in f:
            r.error(f["actions"].span, "robot.actions must name at least one action, e.g. [grasp]")
        if name is None or arm is None or not actions:
            return None
        labels = _dedupe_actions(r, actions, "robot")
        return Robot(name=name, actions=tuple(labels), arm=arm, span=node.span, action_spans=_spans_of(actions, labels))

    # -- objects --------------------------------------------------------------------------

    def objects(self, node: Node, robot: Robot | None) -> list[SceneObject] | None:
        r = self.r
        if node.kind == "scalar" and node.value is None:
            return []
        if node.kind != "seq":
            r.error(node.span, f"objects must be a list of objects (each with a name); found {describe(node)}")
            return None
        out: list[SceneObject] = []
        seen: dict[str, Span] = {}
        ok = True
        for item in node.value:
            name_node = _peek(item, "name")
            name = name_node.value if name_node is not None and isinstance(name_node.value, str) else None
            name_span = name_node.span if name_node is not None else item.span
            if name is not None and name in seen:
                first = seen[name]
                r.error(name_span, f"object '{name}' is defined twice (first at {first.line}:{first.col}); give each object its own name")
                ok = False
            elif name is not None and robot is not None and name == robot.name:
                r.error(name_span, f"object '{name}' has the robot's name; rename one of them")
                ok = False
            elif name is not None:
                seen[name] = name_span
            obj = self.object(item)
            if obj is None:
                ok = False
            else:
                out.append(obj)
        return out if ok else None

    def object(self, node: Node) -> SceneObject | None:
        r = self.r
        peeked = _peek(node, "name")
        label = f"object '{peeked.value}'" if peeked is not None and isinstance(peeked.value, str) and len(peeked.value) <= 64 else "an object"
        f = r.fields(node, label, OBJECT_FIELDS, ("name",))
        if f is None:
            return None
        name = r.identifier(f["name"], "object name") if "name" in f else None
        where = f"object '{name}'" if name else "the object"
        span = f["name"].span if "name" in f else node.span
        pose = self.pose(f["pose"], where) if "pose" in f else Pose()
        actions = self.label_list(f["actions"], f"{where}: actions") if "actions" in f else []
        slots = self.slot_list(f["slots"], where) if "slots" in f else []
        states: list[ObjectState] | None = []
        initial = None
        if "states" in f:
            states = self.states(f["states"], where)
            if "initial" not in f:
                r.error(f["states"].span, f"{where} has states, so it needs 'initial: STATE' (one of its states)")
                states = None
        if "initial" in f:
            initial = r.identifier(f["initial"], f"{where}: initial")
            if "states" not in f:
                r.error(f["initial"].span, f"{where} has 'initial' but no 'states'; add states or remove initial")
                initial = None
            elif states and initial is not None and initial not in {s.name for s in states}:
                names = ", ".join(s.name for s in states)
                r.error(f["initial"].span, f"{where}: initial state '{initial}' is not one of its states ({names}){suggest(initial, [s.name for s in states])}")
                initial = None
        if (name is None or pose is None or actions is None or slots is None or states is None
                or ("initial" in f and initial is None)):
            return None
        self.check_slot_duplicates(where, slots, [s.slots for s in states] or [[]])
        labels = _dedupe_actions(self.r, actions, where)
        return SceneObject(
            name=name, pose=pose, actions=tuple(labels), slots=tuple(slots), states=tuple(states),
            initial=initial, span=span, action_spans=_spans_of(actions, labels),
        )

    def states(self, node: Node, where: str) -> list[ObjectState] | None:
        r = self.r
        if node.kind != "map" or not node.value:
            r.error(node.span, f"{where}: states must be a mapping of state names to {{actions, slots}}, with at least one state")
            return None
        out: list[ObjectState] = []
        seen: dict[str, Span] = {}
        ok = True
        for key, body in node.value:
            name = r.identifier(key, f"{where}: state name")
            if name is None:
                ok = False
                continue
            if name in seen:
                first = seen[name]
                r.error(key.span, f"{where}: state '{name}' is given twice (first at {first.line}:{first.col})")
                ok = False
                continue
            seen[name] = key.span
            if body.kind == "scalar" and body.value is None:
                out.append(ObjectState(name=name, span=key.span))
                continue
            f = r.fields(body, f"{where}, state '{name}'", STATE_FIELDS)
            if f is None:
                ok = False
                continue
            actions = self.label_list(f["actions"], f"{where}, state '{name}': actions") if "actions" in f else []
            slots = self.slot_list(f["slots"], f"{where}, state '{name}'") if "slots" in f else []
            if actions is None or slots is None:
                ok = False
                continue
            labels = _dedupe_actions(r, actions, where)
            out.append(ObjectState(name=name, actions=tuple(labels), slots=tuple(slots), span=key.span, action_spans=_spans_of(actions, labels)))
        return out if ok else None

    def pose(self, node: Node, where: str) -> Pose | None:
        r = self.r
        f = r.fields(node, f"{where}: pose", POSE_FIELDS)
        if f is None:
            return None
        position = r.vector(f["position"], f"{where}: pose.position", 3, "length") if "position" in f else (0.0, 0.0, 0.0)
        rpy = quaternion = None
        bad = position is None
        if "rpy" in f and "quaternion" in f:
            r.error(f["quaternion"].span, f"{where}: pose has both 'rpy' and 'quaternion'; give only one")
            return None
        if "rpy" in f:
            rpy = r.vector(f["rpy"], f"{where}: pose.rpy", 3, "angle")
            bad |= rpy is None
        if "quaternion" in f:
            quaternion = r.vector(f["quaternion"], f"{where}: pose.quaternion", 4)
            if quaternion is not None and math.hypot(*quaternion) < 1e-9:
                r.error(f["quaternion"].span, f"{where}: pose.quaternion has zero length; the identity is [0, 0, 0, 1]")
                quaternion = None
            bad |= quaternion is None
        if bad:
            return None
        return Pose(position=position, rpy=rpy, quaternion=quaternion)  # type: ignore[arg-type]  # r.vector(.., n) gives n numbers

    # -- slots ----------------------------------------------------------------------------

    def slot_list(self, node: Node, where: str) -> list[Slot] | None:
        if node.kind != "seq":
            self.r.error(node.span, f"{where}: slots must be a list of labels or {{name, approach|region}} mappings; found {describe(node)}")
            return None
        slots = [self.slot(item, where) for item in node.value]
        return None if any(s is None for s in slots) else slots  # type: ignore[return-value]

    def slot(self, node: Node, where: str) -> Slot | None:
        r = self.r
        if node.kind == "scalar":
            label = r.identifier(node, f"{where}: slot label")
            return Slot(label=label, span=node.span) if label else None
        f = r.fields(node, f"{where}: slot", SLOT_FIELDS, ("name",))
        if f is None:
            return None
        label = r.identifier(f["name"], f"{where}: slot name") if "name" in f else None
        if "approach" in f and "region" in f:
            r.error(f["region"].span, f"{where}: slot '{label}' has both 'approach' and 'region'; give at most one")
            return None
        approach = self.approach(f["approach"], f"{where}: slot '{label}'") if "approach" in f else None
        region = self.region(f["region"], f"{where}: slot '{label}'") if "region" in f else None
        if label is None or ("approach" in f and approach is None) or ("region" in f and region is None):
            return None
        return Slot(label=label, approach=approach, region=region, span=f["name"].span)

    def approach(self, node: Node, where: str) -> Funnel | None:
        r = self.r
        if node.kind == "scalar" and node.value is None:
            return Funnel()
        f = r.fields(node, f"{where}: approach", APPROACH_FIELDS)
        if f is None:
            return None
        point = r.vector(f["point"], f"{where}: approach.point", 3, "length") if "point" in f else DEFAULT_POINT
        axis = r.vector(f["axis"], f"{where}: approach.axis", 3) if "axis" in f else DEFAULT_AXIS
        if axis is not None:
            norm = math.sqrt(sum(a * a for a in axis))
            if norm < 1e-12:
                r.error(f["axis"].span, f"{where}: approach.axis has zero length; give the approach direction, e.g. [0, 0, 1]")
                axis = None
            elif abs(norm - 1.0) > 1e-12:  # a unit axis stays as written, so it reads back equal
                axis = tuple(a / norm for a in axis)
        radius = self.positive(f, "radius", where, DEFAULT_RADIUS)
        depth = self.positive(f, "depth", where, DEFAULT_DEPTH)
        if point is None or axis is None or radius is None or depth is None:
            return None
        return Funnel(point=point, axis=axis, radius=radius, depth=depth)  # type: ignore[arg-type]  # 3 numbers each

    def positive(self, f: dict[str, Node], key: str, where: str, default: float) -> float | None:
        if key not in f:
            return default
        v = self.r.number(f[key], f"{where}: approach.{key}", "length")
        if v is not None and v <= 0:
            self.r.error(f[key].span, f"{where}: approach.{key} must be greater than 0; found {v:g} m")
            return None
        return v

    def region(self, node: Node, where: str) -> Region | None:
        r = self.r
        f = r.fields(node, f"{where}: region", REGION_FIELDS, ("center", "size"))
        if f is None:
            return None
        center = r.vector(f["center"], f"{where}: region.center", 3, "length") if "center" in f else None
        size = r.vector(f["size"], f"{where}: region.size", 3, "length") if "size" in f else None
        if size is not None and min(size) <= 0:
            r.error(f["size"].span, f"{where}: every region.size must be greater than 0; found [{', '.join(f'{s:g}' for s in size)}] m")
            size = None
        if center is None or size is None:
            return None
        return Region(center=center, size=size)  # type: ignore[arg-type]  # r.vector(.., 3) gives 3 numbers

    # -- shared helpers -------------------------------------------------------------------

    def label_list(self, node: Node, what: str) -> list[tuple[str, Span]] | None:
        return self.r.labels(node, what)

    def check_slot_duplicates(self, where: str, shared: list[Slot], per_state: list[tuple[Slot, ...] | list[Slot]]) -> None:
        for extra in per_state:
            seen: dict[str, Slot] = {}
            for slot in list(shared) + list(extra):
                if slot.label in seen:
                    first = seen[slot.label].span
                    at = f" (first at {first.line}:{first.col})" if first else ""
                    self.r.error(slot.span, f"{where}: slot '{slot.label}' is given twice{at}; one slot per label")
                else:
                    seen[slot.label] = slot


def _dedupe_actions(r: Reader, actions: list[tuple[str, Span]], where: str) -> list[str]:
    out: list[str] = []
    for label, span in actions:
        if label in out:
            r.warn(span, f"{where}: action '{label}' is listed twice; the second is ignored")
        else:
            out.append(label)
    return out


def _peek(node: Node, key: str) -> Node | None:
    """A mapping's field before validation, to name the thing in messages."""
    if node.kind != "map":
        return None
    pairs: tuple[tuple[Node, Node], ...] = node.value
    for k, v in pairs:
        if k.kind == "scalar" and k.value == key and v.kind == "scalar":
            return v
    return None


def _spans_of(written: list[tuple[str, Span]], kept: list[str]) -> tuple[Span, ...]:
    first: dict[str, Span] = {}
    for label, span in written:
        first.setdefault(label, span)
    return tuple(first[label] for label in kept)



def build_scene(tree: Node, source: str, sha256: str | None = None) -> tuple[Scene, list[Diagnostic]]:
    """Validate a spanned tree into a Scene; raise SceneError listing every problem.

    Returns the scene and its warnings (labels no slot accepts, edges from objects the robot
    cannot hold, unknown robot models).
    """
    builder = _SceneBuilder()
    scene = builder.scene(tree, source, sha256)
    diagnostics = sorted(builder.r.diagnostics, key=_order)
    if scene is None:
        raise SceneError(diagnostics)
    from afford.compiler.affordance_graph import graph_warnings

    warnings = diagnostics + graph_warnings(scene)
    return scene, warnings


def _order(d: Diagnostic) -> tuple[int, int, int]:
    s = d.span
    return (0, s.line, s.col) if s else (1, 0, 0)
