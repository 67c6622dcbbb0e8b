"""The scene's `robot`: a known robot or a URDF, its arm, actions and the contact actions among them."""

from __future__ import annotations

from typing import cast

from afford.errors import Span
from afford.robots import MAX_ARM_JOINTS, arms_of, known_robots
from afford.scene.fields import URDF_NAME, Reader, describe, suggest
from afford.scene.limits import MAX_NAME_LENGTH
from afford.scene.model import URDF_ROBOT_NAME, Robot, Vec3
from afford.scene.spanned_tree import Node
from afford.scene.validate_labels import dedupe_actions, spans_of
from afford.scene.validate_shape import read_shape_file

ROBOT_FIELDS = ("name", "arm", "actions", "contact", "urdf", "tool", "joints", "tool_offset")
URDF_FIELDS = ("tool", "joints", "tool_offset")  # only with `urdf`
KNOWN_ROBOTS = known_robots()


def read_robot(r: Reader, node: Node) -> Robot | None:
    f = r.fields(node, "robot", ROBOT_FIELDS, ("actions",))
    if f is None:
        return None
    urdf = read_shape_file(r, f["urdf"], "robot", "robot.urdf", "arms/my_arm.urdf") if "urdf" in f else None
    name = _read_name(r, f, node)
    arm = _read_arm(r, f, name) if name is not None else None
    arm_ok = arm is not None or name is None
    model = _read_urdf_fields(r, f) if "urdf" in f else _refuse_urdf_fields(r, f, name)
    actions = r.labels(f["actions"], "robot.actions") if "actions" in f else None
    if actions is not None and not actions and "actions" in f:
        r.error(f["actions"].span, "robot.actions must name at least one action, e.g. [grasp]")
    if name is None or not arm_ok or not actions or model is None or ("urdf" in f and urdf is None):
        return None
    labels = dedupe_actions(r, actions, "robot")
    contact = read_contact(r, f["contact"], labels) if "contact" in f else ([], ())
    if contact is None:
        return None
    tool, joints, offset = model
    return Robot(name=name, actions=tuple(labels), arm=arm or "", span=node.span, action_spans=spans_of(actions, labels),
                 contact=tuple(contact[0]), contact_spans=tuple(contact[1]), urdf=urdf, tool=tool, joints=joints,
                 tool_offset=offset)


def _read_name(r: Reader, f: dict[str, Node], node: Node) -> str | None:
    """A known robot's name; or, with `urdf`, any name but those (default URDF_ROBOT_NAME)."""
    if "name" not in f:
        if "urdf" in f:
            return URDF_ROBOT_NAME
        r.error(node.span, "robot is missing the required field 'name' (a known robot: "
                           f"{', '.join(KNOWN_ROBOTS)}; or give robot.urdf and robot.tool)")
        return None
    name = r.identifier(f["name"], "robot.name")
    if name is None:
        return None
    if "urdf" in f and name in KNOWN_ROBOTS:
        r.error(f["name"].span, f"robot.name '{name}' is a robot afford knows; a robot from a URDF "
                                "takes another name (or drop robot.urdf)")
        return None
    if "urdf" not in f and name not in KNOWN_ROBOTS:
        r.error(f["name"].span, f"unknown robot '{name}': known robots are {', '.join(KNOWN_ROBOTS)}; "
                                f"any other arm needs robot.urdf and robot.tool{suggest(name, KNOWN_ROBOTS)}")
        return None
    return name


def _read_arm(r: Reader, f: dict[str, Node], name: str) -> str | None:
    """The arm of a two-armed robot (default its first); a one-armed robot takes none ("")."""
    arms = arms_of(name) if name in KNOWN_ROBOTS else ()
    if not arms:
        if "arm" in f:
            r.error(f["arm"].span, f"robot {name} has one arm: remove robot.arm")
            return None
        return ""
    return r.choice(f["arm"], "robot.arm", arms) if "arm" in f else arms[0]


def _refuse_urdf_fields(r: Reader, f: dict[str, Node], name: str | None) -> tuple[None, None, Vec3]:
    for key in URDF_FIELDS:
        if key in f:
            r.error(f[key].span, f"robot.{key} belongs to a robot given by its URDF (robot.urdf); "
                                 f"{'robot ' + name if name else 'a known robot'} has its own")
    return None, None, (0.0, 0.0, 0.0)


def _read_urdf_fields(r: Reader, f: dict[str, Node]) -> tuple[str, tuple[str, ...] | None, Vec3] | None:
    """robot.tool (required), robot.joints (optional, base to tool), robot.tool_offset (a length)."""
    if "tool" not in f:
        r.error(f["urdf"].span, "robot.urdf needs robot.tool: the name of the tool's link or frame in the URDF")
        return None
    tool = _urdf_name(r, f["tool"], "robot.tool")
    joints: tuple[str, ...] | None = None
    ok = tool is not None
    if "joints" in f:
        joints = _read_joints(r, f["joints"])
        ok = ok and joints is not None
    offset = r.vector(f["tool_offset"], "robot.tool_offset", 3, "length") if "tool_offset" in f else (0.0, 0.0, 0.0)
    if not ok or offset is None or tool is None:
        return None
    return tool, joints, cast(Vec3, offset)


def _read_joints(r: Reader, node: Node) -> tuple[str, ...] | None:
    if node.kind != "seq" or not 0 < len(node.value) <= MAX_ARM_JOINTS:
        r.error(node.span, f"robot.joints must be a list of 1 to {MAX_ARM_JOINTS} joint names, base to tool; "
                           f"found {describe(node)}")
        return None
    names = [_urdf_name(r, item, "a name in robot.joints") for item in node.value]
    if any(n is None for n in names):
        return None
    seen: set[str] = set()
    for item, n in zip(node.value, names):
        if n in seen:
            r.error(item.span, f"robot.joints names '{n}' twice; list each joint once")
            return None
        seen.add(cast(str, n))
    return tuple(cast("list[str]", names))


def _urdf_name(r: Reader, node: Node, what: str) -> str | None:
    v = node.value if node.kind == "scalar" else None
    if not isinstance(v, str) or isinstance(v, bool) or len(v) > MAX_NAME_LENGTH or not URDF_NAME.match(v):
        r.error(node.span, f"{what} must be a link, frame or joint name of the URDF (letters, digits, "
                           f"'_' or '-', at most {MAX_NAME_LENGTH}); found {describe(node)}")
        return None
    return v


def read_contact(r: Reader, node: Node, actions: list[str]) -> tuple[list[str], list[Span]] | None:
    """robot.contact: robot actions that touch without carrying; each one of robot.actions."""
    written = r.labels(node, "robot.contact")
    if written is None:
        return None
    labels: list[str] = []
    spans: list[Span] = []
    ok = True
    for label, span in written:
        if label not in actions:
            r.error(span, f"robot.contact: '{label}' is not one of robot.actions ({', '.join(actions)}); "
                          f"list it in actions too, or remove it from contact{suggest(label, actions)}")
            ok = False
        elif label not in labels:
            labels.append(label)
            spans.append(span)
    return (labels, spans) if ok else None
