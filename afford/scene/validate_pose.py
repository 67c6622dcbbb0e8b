"""An object's pose and any point of the scene [m], within the run time's coordinate bound."""

from __future__ import annotations

from afford.constraints.fixture_bounds import coordinate_problem
from afford.scene.fields import Reader
from afford.scene.model import Pose
from afford.scene.spanned_tree import Node

POSE_FIELDS = ("position", "rpy", "quaternion")


def read_pose(r: Reader, node: Node, where: str) -> Pose | None:
    """`pose: {position, rpy | quaternion}`; an all-zero quaternion is refused."""
    f = r.fields(node, f"{where}: pose", POSE_FIELDS)
    if f is None:
        return None
    position = read_point(r, f, "position", f"{where}: pose.position", (0.0, 0.0, 0.0))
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
    span = f["position"].span if "position" in f else node.span
    return Pose(position=position, rpy=rpy, quaternion=quaternion, span=span)  # type: ignore[arg-type]  # r.vector(.., n) gives n numbers


def read_point(r: Reader, f: dict[str, Node], key: str, what: str,
               default: tuple[float, ...] | None) -> tuple[float, ...] | None:
    """A position, point or centre [m]: three numbers each within the run time's bound."""
    if key not in f:
        return default
    v = r.vector(f[key], what, 3, "length")
    if v is None:
        return None
    items: tuple[Node, ...] = f[key].value  # a seq of 3: vector() checked
    for i, x in enumerate(v):
        problem = coordinate_problem(x)
        if problem:
            r.error(items[i].span, f"{what}[{i}] {problem}")
            return None
    return v
