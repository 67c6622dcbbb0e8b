"""The scene's `objects`: names unique, each with pose, actions, slots, states and shape.

A stateful object lists its states (each with its own actions and slots) and the initial
one; a slot's `becomes` names one of its object's states.
"""

from __future__ import annotations

from collections.abc import Iterable

from afford.errors import Span
from afford.scene.fields import Reader, describe, suggest
from afford.scene.model import ObjectState, Pose, Robot, SceneObject, Slot
from afford.scene.spanned_tree import Node
from afford.scene.validate_labels import dedupe_actions, spans_of
from afford.scene.validate_pose import read_pose
from afford.scene.validate_shape import read_shape
from afford.scene.validate_slot import read_slot_list

MAX_MASS = 1000.0  # [kg]: heavier is not a thing a gripper meets
OBJECT_FIELDS = ("name", "pose", "actions", "slots", "states", "initial", "shape", "mass", "fixed")
STATE_FIELDS = ("actions", "slots")
MAX_LISTED = 20  # names listed in one message: each of many errors must not list thousands


def read_objects(r: Reader, node: Node, robot: Robot | None) -> list[SceneObject] | None:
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
        obj = read_object(r, item)
        if obj is None:
            ok = False
        else:
            out.append(obj)
    return out if ok else None


def read_object(r: Reader, node: Node) -> SceneObject | None:
    peeked = _peek(node, "name")
    label = f"object '{peeked.value}'" if peeked is not None and isinstance(peeked.value, str) and len(peeked.value) <= 64 else "an object"
    f = r.fields(node, label, OBJECT_FIELDS, ("name",))
    if f is None:
        return None
    name = r.identifier(f["name"], "object name") if "name" in f else None
    where = f"object '{name}'" if name else "the object"
    span = f["name"].span if "name" in f else node.span
    pose = read_pose(r, f["pose"], where) if "pose" in f else Pose()
    actions = r.labels(f["actions"], f"{where}: actions") if "actions" in f else []
    slots = read_slot_list(r, f["slots"], where) if "slots" in f else []
    states: list[ObjectState] | None = []
    initial = None
    if "states" in f:
        states = read_states(r, f["states"], where)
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
    shape = read_shape(r, f["shape"], where) if "shape" in f else None
    mass, fixed = read_physics_fields(r, f, where)
    if (name is None or pose is None or actions is None or slots is None or states is None
            or ("initial" in f and initial is None) or ("shape" in f and shape is None)
            or ("mass" in f and mass is None) or fixed is None):
        return None
    check_slot_duplicates(r, where, slots, [s.slots for s in states] or [[]])
    if not check_effects(r, where, slots, states):
        return None
    labels = dedupe_actions(r, actions, where)
    return SceneObject(
        name=name, pose=pose, actions=tuple(labels), slots=tuple(slots), states=tuple(states),
        initial=initial, span=span, action_spans=spans_of(actions, labels), shape=shape,
        mass=mass, fixed=fixed,
    )


def read_physics_fields(r: Reader, f: dict[str, Node], where: str) -> tuple[float | None, bool | None]:
    """`mass` (kg, > 0, at most MAX_MASS) and `fixed` (true or false); both need a `shape`."""
    mass = r.number(f["mass"], f"{where}: mass") if "mass" in f else None
    if mass is not None and not 0 < mass <= MAX_MASS:
        r.error(f["mass"].span, f"{where}: mass must be more than 0 and at most {MAX_MASS:g} kg; found {mass:g}")
        mass = None
    fixed: bool | None = False
    if "fixed" in f:
        fixed = f["fixed"].value if f["fixed"].kind == "scalar" else None
        if not isinstance(fixed, bool):
            r.error(f["fixed"].span, f"{where}: fixed must be true or false; found {describe(f['fixed'])}")
            fixed = None
    for key in ("mass", "fixed"):
        if key in f and "shape" not in f:
            r.error(f[key].span, f"{where}: '{key}' is for the physics, which needs the object's shape; add a shape")
    if mass is not None and fixed:
        r.error(f["mass"].span, f"{where}: a fixed object does not move, so it takes no mass; remove one of them")
    return mass, fixed


def read_states(r: Reader, node: Node, where: str) -> list[ObjectState] | None:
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
        actions = r.labels(f["actions"], f"{where}, state '{name}': actions") if "actions" in f else []
        slots = read_slot_list(r, f["slots"], f"{where}, state '{name}'") if "slots" in f else []
        if actions is None or slots is None:
            ok = False
            continue
        labels = dedupe_actions(r, actions, where)
        out.append(ObjectState(name=name, actions=tuple(labels), slots=tuple(slots), span=key.span, action_spans=spans_of(actions, labels)))
    return out if ok else None


def check_effects(r: Reader, where: str, shared: list[Slot], states: list[ObjectState]) -> bool:
    """`becomes` names one of the object's own states, and only a stateful object has one."""
    names = [s.name for s in states]
    known = set(names)
    listed = ", ".join(names[:MAX_LISTED]) + (", ..." if len(names) > MAX_LISTED else "")
    ok = True
    for slot in list(shared) + [x for s in states for x in s.slots]:
        if slot.becomes is None:
            continue
        if not names:
            r.error(slot.becomes_span, f"{where}: slot '{slot.label}' has 'becomes: {slot.becomes}' but {where} "
                                       f"has no states; give it states and initial, or remove becomes")
            ok = False
        elif slot.becomes not in known:
            r.error(slot.becomes_span, f"{where}: slot '{slot.label}' becomes '{slot.becomes}', which is not one of "
                                       f"its states ({listed}){suggest(slot.becomes, names)}")
            ok = False
    return ok


def check_slot_duplicates(r: Reader, where: str, shared: list[Slot],
                          per_state: list[tuple[Slot, ...] | list[Slot]]) -> None:
    """One slot per label, in the shared slots plus each state's own.

    The shared slots are checked once, each state's own against them: linear in the slots
    written, not in states x shared slots.
    """
    common = _first_of_each(r, where, shared, {})
    for extra in per_state:
        _first_of_each(r, where, extra, common)


def _first_of_each(r: Reader, where: str, slots: Iterable[Slot], before: dict[str, Slot]) -> dict[str, Slot]:
    """The first slot of each label of `slots`; a label already seen, here or in `before`
    (left as it is), is an error at the slot that repeats it."""
    seen: dict[str, Slot] = {}
    for slot in slots:
        first_slot = before.get(slot.label) or seen.get(slot.label)
        if first_slot is not None:
            first = first_slot.span
            at = f" (first at {first.line}:{first.col})" if first else ""
            r.error(slot.span, f"{where}: slot '{slot.label}' is given twice{at}; one slot per label")
        else:
            seen[slot.label] = slot
    return seen


def _peek(node: Node, key: str) -> Node | None:
    """A mapping's field before validation, to name the thing in messages."""
    if node.kind != "map":
        return None
    pairs: tuple[tuple[Node, Node], ...] = node.value
    for k, v in pairs:
        if k.kind == "scalar" and k.value == key and v.kind == "scalar":
            return v
    return None
