"""The scene's `robot`: its model name, arm, actions and the contact actions among them."""

from __future__ import annotations

from afford.errors import Span
from afford.scene.fields import Reader, suggest
from afford.scene.model import Robot
from afford.scene.spanned_tree import Node
from afford.scene.validate_labels import dedupe_actions, spans_of

ROBOT_FIELDS = ("name", "arm", "actions", "contact")
KNOWN_ROBOTS = ("baxter",)


def read_robot(r: Reader, node: Node) -> Robot | None:
    f = r.fields(node, "robot", ROBOT_FIELDS, ("name", "actions"))
    if f is None:
        return None
    name = r.identifier(f["name"], "robot.name") if "name" in f else None
    if name is not None and name not in KNOWN_ROBOTS:
        r.warn(f["name"].span, f"robot '{name}' has no kinematic model in afford: compiling works, the run time needs {', '.join(KNOWN_ROBOTS)}")
    arm = r.choice(f["arm"], "robot.arm", ("left", "right")) if "arm" in f else "left"
    actions = r.labels(f["actions"], "robot.actions") if "actions" in f else None
    if actions is not None and not actions and "actions" in f:
        r.error(f["actions"].span, "robot.actions must name at least one action, e.g. [grasp]")
    if name is None or arm is None or not actions:
        return None
    labels = dedupe_actions(r, actions, "robot")
    contact = read_contact(r, f["contact"], labels) if "contact" in f else ([], ())
    if contact is None:
        return None
    return Robot(name=name, actions=tuple(labels), arm=arm, span=node.span, action_spans=spans_of(actions, labels),
                 contact=tuple(contact[0]), contact_spans=tuple(contact[1]))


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
