"""The spanned tree -> the validated scene model, with every problem reported at once."""

from __future__ import annotations

import math
from typing import cast

from afford.constraints.fixture_bounds import coordinate_problem, length_problem
from afford.errors import Diagnostic, SceneError, Span
from afford.scene.fields import ANGLE_UNITS, LENGTH_UNITS, Reader, describe, suggest
from afford.scene.limits import MAX_EDGES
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
    Shape,
    Slot,
    Vec3,
)
from afford.scene.spanned_tree import Node

FORMAT_VERSION = 1
ROOT_FIELDS = ("afford", "scene", "units", "robot", "objects")
ROBOT_FIELDS = ("name", "arm", "actions", "contact")
OBJECT_FIELDS = ("name", "pose", "actions", "slots", "states", "initial", "shape")
SHAPE_FIELDS = ("kind", "size", "radius", "height", "file", "scale", "offset")
SHAPE_NEEDS = {"box": ("size",), "cylinder": ("radius", "height"), "sphere": ("radius",),
               "mesh": ("file",)}
MAX_SHAPE_FILE = 255
POSE_FIELDS = ("position", "rpy", "quaternion")
SLOT_FIELDS = ("name", "approach", "region", "becomes")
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
            if not isinstance(v, int) or isinstance(v, bool) or v != FORMAT_VERSION:  # 1.0 and 1e0 are not 1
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
        contact = self.contact(f["contact"], labels) if "contact" in f else ([], ())
        if contact is None:
            return None
        return Robot(name=name, actions=tuple(labels), arm=arm, span=node.span, action_spans=_spans_of(actions, labels),
                     contact=tuple(contact[0]), contact_spans=tuple(contact[1]))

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
        shape = self.shape(f["shape"], where) if "shape" in f else None
        if (name is None or pose is None or actions is None or slots is None or states is None
                or ("initial" in f and initial is None) or ("shape" in f and shape is None)):
            return None
        self.check_slot_duplicates(where, slots, [s.slots for s in states] or [[]])
        if not self.check_effects(where, slots, states):
            return None
        labels = _dedupe_actions(self.r, actions, where)
        return SceneObject(
            name=name, pose=pose, actions=tuple(labels), slots=tuple(slots), states=tuple(states),
            initial=initial, span=span, action_spans=_spans_of(actions, labels), shape=shape,
        )

    def shape(self, node: Node, where: str) -> Shape | None:
        """`shape: {kind, ...}`: box size; cylinder radius, height; sphere radius; mesh file, scale."""
        r = self.r
        f = r.fields(node, f"{where}: shape", SHAPE_FIELDS, ("kind",))
        if f is None or "kind" not in f:
            return None
        kind = r.choice(f["kind"], f"{where}: shape.kind", tuple(SHAPE_NEEDS))
        if kind is None:
            return None
        ok = True
        for key in SHAPE_NEEDS[kind]:
            if key not in f:
                r.error(f["kind"].span, f"{where}: a {kind} shape needs '{key}'")
                ok = False
        allowed = set(SHAPE_NEEDS[kind]) | {"kind", "offset"} | ({"scale"} if kind == "mesh" else set())
        for key in f:
            if key not in allowed:
                r.error(f[key].span, f"{where}: a {kind} shape has no '{key}'; it takes "
                                     f"{', '.join(sorted(allowed - {'kind'}))}")
                ok = False
        size = r.vector(f["size"], f"{where}: shape.size", 3, "length") if "size" in f else None
        if size is not None and min(size) <= 0:
            r.error(f["size"].span, f"{where}: every shape.size must be greater than 0")
            size = None
        values: dict[str, float | None] = {}
        for key in ("radius", "height"):
            if key in f:
                v = r.number(f[key], f"{where}: shape.{key}", "length")
                if v is not None and v <= 0:
                    r.error(f[key].span, f"{where}: shape.{key} must be greater than 0; found {v:g} m")
                    v = None
                values[key] = v
        scale = r.number(f["scale"], f"{where}: shape.scale") if "scale" in f else 1.0
        if scale is not None and scale <= 0:
            r.error(f["scale"].span, f"{where}: shape.scale must be greater than 0")
            scale = None
        offset = r.vector(f["offset"], f"{where}: shape.offset", 3, "length") if "offset" in f \
            else (0.0, 0.0, 0.0)
        file = self.shape_file(f["file"], where) if "file" in f else None
        bad = (("size" in f and size is None) or None in values.values() or scale is None
               or offset is None or ("file" in f and file is None))
        if not ok or bad or scale is None:  # (`bad` holds scale is None: for mypy)
            return None
        # r.vector(.., 3) gives 3 numbers
        return Shape(kind=kind, size=cast("Vec3 | None", size), radius=values.get("radius"),
                     height=values.get("height"), file=file, scale=float(scale), offset=cast(Vec3, offset))

    def shape_file(self, node: Node, where: str) -> str | None:
        """A mesh file relative to the scene: no absolute path, no '..', no control characters."""
        v = node.value if node.kind == "scalar" else None
        if not isinstance(v, str) or not v or len(v) > MAX_SHAPE_FILE:
            self.r.error(node.span, f"{where}: shape.file must be a file name of 1 to "
                                    f"{MAX_SHAPE_FILE} characters; found {describe(node)}")
            return None
        parts = v.replace("\\", "/").split("/")
        if v.startswith("/") or ":" in v or ".." in parts or any(ord(c) < 32 or c in '"\\' for c in v):
            self.r.error(node.span, f"{where}: shape.file {v!r} must be a path inside the scene's "
                                    "folder, e.g. meshes/pot.stl")
            return None
        return v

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
        position = self.point(f, "position", f"{where}: pose.position", (0.0, 0.0, 0.0))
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
            if quaternion is not None and not any(quaternion):  # any other size is normalised (safely)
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
        becomes = r.identifier(f["becomes"], f"{where}: slot '{label}': becomes") if "becomes" in f else None
        if label is None or ("approach" in f and approach is None) or ("region" in f and region is None):
            return None
        if "becomes" in f and becomes is None:
            return None
        return Slot(label=label, approach=approach, region=region, span=f["name"].span,
                    becomes=becomes, becomes_span=f["becomes"].span if "becomes" in f else None)

    def approach(self, node: Node, where: str) -> Funnel | None:
        r = self.r
        if node.kind == "scalar" and node.value is None:
            return Funnel()
        f = r.fields(node, f"{where}: approach", APPROACH_FIELDS)
        if f is None:
            return None
        point = self.point(f, "point", f"{where}: approach.point", DEFAULT_POINT)
        axis = r.vector(f["axis"], f"{where}: approach.axis", 3) if "axis" in f else DEFAULT_AXIS
        if axis is not None:
            unit = unit_vector(axis)
            if unit is None:
                r.error(f["axis"].span, f"{where}: approach.axis has zero length; give the approach direction, e.g. [0, 0, 1]")
                axis = None
            elif abs(math.hypot(*axis) - 1.0) > 1e-12:  # a unit axis stays as written, so it reads back equal
                axis = unit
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
        problem = length_problem(v) if v is not None else None
        if problem:
            self.r.error(f[key].span, f"{where}: approach.{key} {problem}")
            return None
        return v

    def point(self, f: dict[str, Node], key: str, what: str, default: tuple[float, ...] | None) -> tuple[float, ...] | None:
        """A position, point or centre [m]: three numbers each within the run time's bound."""
        if key not in f:
            return default
        v = self.r.vector(f[key], what, 3, "length")
        if v is None:
            return None
        items: tuple[Node, ...] = f[key].value  # a seq of 3: vector() checked
        for i, x in enumerate(v):
            problem = coordinate_problem(x)
            if problem:
                self.r.error(items[i].span, f"{what}[{i}] {problem}")
                return None
        return v

    def region(self, node: Node, where: str) -> Region | None:
        r = self.r
        f = r.fields(node, f"{where}: region", REGION_FIELDS, ("center", "size"))
        if f is None:
            return None
        center = self.point(f, "center", f"{where}: region.center", None)
        size = r.vector(f["size"], f"{where}: region.size", 3, "length") if "size" in f else None
        if size is not None and min(size) <= 0:
            r.error(f["size"].span, f"{where}: every region.size must be greater than 0; found [{', '.join(f'{s:g}' for s in size)}] m")
            size = None
        for i, edge in enumerate(size or ()):
            problem = length_problem(edge)
            if problem:
                r.error(f["size"].value[i].span, f"{where}: region.size[{i}] {problem}")
                size = None
                break
        if center is None or size is None:
            return None
        return Region(center=center, size=size)  # type: ignore[arg-type]  # r.vector(.., 3) gives 3 numbers

    # -- contact actions and state effects (issue 10) ----------------------------------

    def contact(self, node: Node, actions: list[str]) -> tuple[list[str], list[Span]] | None:
        """robot.contact: robot actions that touch without carrying; each one of robot.actions."""
        written = self.r.labels(node, "robot.contact")
        if written is None:
            return None
        labels: list[str] = []
        spans: list[Span] = []
        ok = True
        for label, span in written:
            if label not in actions:
                self.r.error(span, f"robot.contact: '{label}' is not one of robot.actions ({', '.join(actions)}); "
                                   f"list it in actions too, or remove it from contact{suggest(label, actions)}")
                ok = False
            elif label not in labels:
                labels.append(label)
                spans.append(span)
        return (labels, spans) if ok else None

    def check_effects(self, where: str, shared: list[Slot], states: list[ObjectState]) -> bool:
        """`becomes` names one of the object's own states, and only a stateful object has one."""
        names = [s.name for s in states]
        ok = True
        for slot in list(shared) + [x for s in states for x in s.slots]:
            if slot.becomes is None:
                continue
            if not names:
                self.r.error(slot.becomes_span, f"{where}: slot '{slot.label}' has 'becomes: {slot.becomes}' but {where} "
                                                f"has no states; give it states and initial, or remove becomes")
                ok = False
            elif slot.becomes not in names:
                self.r.error(slot.becomes_span, f"{where}: slot '{slot.label}' becomes '{slot.becomes}', which is not one of "
                                                f"its states ({', '.join(names)}){suggest(slot.becomes, names)}")
                ok = False
        return ok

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


def unit_vector(v: tuple[float, ...]) -> tuple[float, ...] | None:
    """v / |v| without overflow or underflow (scaled by its largest part first); None if zero."""
    big = max(abs(x) for x in v)
    if big == 0:
        return None
    scaled = [x / big for x in v]
    norm = math.hypot(*scaled)
    return tuple(x / norm for x in scaled)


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



def build_scene(tree: Node, source: str, sha256: str | None = None,
                max_edges: int = MAX_EDGES) -> tuple[Scene, list[Diagnostic]]:
    """Validate a spanned tree into a Scene; raise SceneError listing every problem.

    Returns the scene and its warnings (labels no slot accepts, edges from objects the robot
    cannot hold, unknown robot models). A scene that expands into more than `max_edges`
    affordance edges is a SceneError (see afford.scene.limits.MAX_EDGES).
    """
    builder = _SceneBuilder()
    scene = builder.scene(tree, source, sha256)
    diagnostics = sorted(builder.r.diagnostics, key=_order)
    if scene is None:
        raise SceneError(diagnostics)
    from afford.compiler.affordance_graph import graph_warnings

    warnings = diagnostics + graph_warnings(scene, max_edges)
    return scene, warnings


def _order(d: Diagnostic) -> tuple[int, int, int]:
    s = d.span
    return (0, s.line, s.col) if s else (1, 0, 0)
