"""The validated, immutable scene model: lengths in metres, angles in radians, base frame.

Instances are built by `afford.scene.validate` from either front end; equality ignores source
positions, so a scene converted YAML -> DSL -> YAML compares equal to the original.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from afford.errors import Span

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]

DEFAULT_POINT: Vec3 = (0.0, 0.0, 0.0)
DEFAULT_AXIS: Vec3 = (0.0, 0.0, 1.0)
DEFAULT_RADIUS = 0.10  # [m]
DEFAULT_DEPTH = 0.40  # [m]


def _nospan() -> Span | None:
    return field(default=None, compare=False, repr=False)


def rpy_matrix(rpy: Vec3) -> np.ndarray:
    """Rotation matrix of roll-pitch-yaw angles [rad]: R = Rz(yaw) Ry(pitch) Rx(roll) (URDF)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def quaternion_matrix(q: Quat) -> np.ndarray:
    """Rotation matrix of a quaternion (x, y, z, w), normalised first.

    Scaled by its largest part before the norm, so [1e154] * 4 (whose squares overflow)
    and [1e-200] * 4 (whose squares vanish) give the rotation they mean, not the identity.
    """
    a = np.asarray(q, dtype=float)
    a = a / np.max(np.abs(a))
    x, y, z, w = a / np.linalg.norm(a)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


@dataclass(frozen=True, slots=True)
class Pose:
    """An object frame in the robot base frame. At most one of rpy and quaternion is set."""

    position: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 | None = None
    quaternion: Quat | None = None
    span: Span | None = _nospan()  # where the position is written (a warning's place)

    def rotation(self) -> np.ndarray:
        if self.quaternion is not None:
            return quaternion_matrix(self.quaternion)
        if self.rpy is not None:
            return rpy_matrix(self.rpy)
        return np.eye(3)

    def matrix(self) -> np.ndarray:
        """4x4 homogeneous transform base <- object."""
        t = np.eye(4)
        t[:3, :3] = self.rotation()
        t[:3, 3] = self.position
        return t


@dataclass(frozen=True, slots=True)
class Funnel:
    """An approach funnel in the object frame; axis is unit length."""

    point: Vec3 = DEFAULT_POINT
    axis: Vec3 = DEFAULT_AXIS
    radius: float = DEFAULT_RADIUS
    depth: float = DEFAULT_DEPTH


@dataclass(frozen=True, slots=True)
class Region:
    """A box-shaped interaction region in the object frame; every size > 0."""

    center: Vec3
    size: Vec3


@dataclass(frozen=True, slots=True)
class Slot:
    """Something that can be done to an object. A bare label has neither approach nor region."""

    label: str
    approach: Funnel | None = None
    region: Region | None = None
    span: Span | None = _nospan()
    # The state the slot's object is in once this is done to it (`becomes: open`), or None.
    becomes: str | None = None
    becomes_span: Span | None = _nospan()
    fixture_span: Span | None = _nospan()  # where its approach or region is written

    @property
    def constraint(self) -> Funnel | Region:
        """The fixture this slot asks for: its region, its funnel, or the default funnel."""
        if self.region is not None:
            return self.region
        return self.approach if self.approach is not None else Funnel()


SHAPE_KINDS = ("box", "cylinder", "sphere", "mesh")


@dataclass(frozen=True, slots=True)
class Shape:
    """How an object looks (the viewer draws it; the compiler ignores it), in the object frame.

    box: `size` (full edges); cylinder: `radius`, `height` (along the object's z); sphere:
    `radius`; mesh: `file` (relative to the scene file) and `scale`. `offset` moves the shape's
    centre from the object's origin [m].
    """

    kind: str
    size: Vec3 | None = None
    radius: float | None = None
    height: float | None = None
    file: str | None = None
    scale: float = 1.0
    offset: Vec3 = (0.0, 0.0, 0.0)


@dataclass(frozen=True, slots=True)
class ObjectState:
    """One state of a stateful object, with the actions and slots only it has."""

    name: str
    actions: tuple[str, ...] = ()
    slots: tuple[Slot, ...] = ()
    span: Span | None = _nospan()
    action_spans: tuple[Span, ...] = field(default=(), compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Facet:
    """What one graph node can do and have done to it: an object, or one state of it."""

    id: str
    object: str
    state: str | None
    actions: tuple[str, ...]
    slots: tuple[Slot, ...]
    action_spans: tuple[Span, ...] = ()

    def slot(self, label: str) -> Slot | None:
        for s in self.slots:
            if s.label == label:
                return s
        return None


@dataclass(frozen=True, slots=True)
class SceneObject:
    name: str
    pose: Pose = Pose()
    actions: tuple[str, ...] = ()
    slots: tuple[Slot, ...] = ()
    states: tuple[ObjectState, ...] = ()
    initial: str | None = None
    span: Span | None = _nospan()
    action_spans: tuple[Span, ...] = field(default=(), compare=False, repr=False)
    shape: Shape | None = None
    # physics only (afford.physics): kilograms, None for the default density; a fixed
    # object (a tray, a table) does not move
    mass: float | None = None
    fixed: bool = False

    @property
    def stateful(self) -> bool:
        return bool(self.states)

    def node_ids(self) -> tuple[str, ...]:
        """Graph node ids: the name, or `name.state` per state (no identifier holds a dot)."""
        if not self.states:
            return (self.name,)
        return tuple(node_id(self.name, s.name) for s in self.states)

    def facets(self) -> tuple[Facet, ...]:
        """One Facet per graph node, the shared actions and slots merged into each state."""
        if not self.states:
            return (Facet(self.name, self.name, None, self.actions, self.slots, self.action_spans),)
        return tuple(self._state_facet(s) for s in self.states)

    def _state_facet(self, state: ObjectState) -> Facet:
        pairs = dict(zip(self.actions, self.action_spans or (None,) * len(self.actions)))
        for label, span in zip(state.actions, state.action_spans or (None,) * len(state.actions)):
            pairs.setdefault(label, span)
        spans = tuple(s for s in pairs.values() if s is not None) if None not in pairs.values() else ()
        return Facet(node_id(self.name, state.name), self.name, state.name, tuple(pairs), self.slots + state.slots, spans)


URDF_ROBOT_NAME = "robot"  # the name of a robot given by its URDF when the scene gives none


@dataclass(frozen=True, slots=True)
class Robot:
    name: str
    actions: tuple[str, ...]
    arm: str = "left"
    span: Span | None = _nospan()
    action_spans: tuple[Span, ...] = field(default=(), compare=False, repr=False)
    # Robot actions that touch the object without carrying it (press, push, pull): ACTION(X)
    # ends by itself when done and gives no FREE_MOTION(X). The others hold (grasp).
    contact: tuple[str, ...] = ()
    contact_spans: tuple[Span, ...] = field(default=(), compare=False, repr=False)
    # Any other serial arm: its URDF (relative to the scene file), the tool's link or frame, the
    # arm's joints base to tool (None: every joint before the tool) and a tool offset [m] in
    # the tool frame. A known robot (afford/robots/) has all of these in its data file.
    urdf: str | None = None
    tool: str | None = None
    joints: tuple[str, ...] | None = None
    tool_offset: Vec3 = (0.0, 0.0, 0.0)


@dataclass(frozen=True, slots=True)
class PhysicsSettings:
    """The scene's `physics`: the ground plane's height in the robot base frame [m]."""

    ground: float = 0.0


@dataclass(frozen=True, slots=True)
class Scene:
    """A whole validated scene. `source` and `sha256` name the file it came from."""

    name: str
    robot: Robot
    objects: tuple[SceneObject, ...] = ()
    version: int = 1
    source: str | None = field(default=None, compare=False)
    sha256: str | None = field(default=None, compare=False)
    physics: PhysicsSettings | None = None
    # the units the file was written in (`units:`); the values above are SI whatever they are,
    # so two scenes in different units compare equal. `afford fmt` writes the text in them.
    length_unit: str = field(default="m", compare=False)
    angle_unit: str = field(default="rad", compare=False)

    def object(self, name: str) -> SceneObject:
        for obj in self.objects:
            if obj.name == name:
                return obj
        raise KeyError(name)


def node_id(obj: str, state: str | None) -> str:
    return obj if state is None else f"{obj}.{state}"


def split_node_id(nid: str) -> tuple[str, str | None]:
    obj, _, state = nid.partition(".")
    return obj, (state or None)
