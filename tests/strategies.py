"""Hypothesis strategies for random valid scene models, shared by the property tests.

`scenes()` draws `afford.scene.model.Scene` values that the validator would build from some
file: identifiers (including DSL keywords and YAML's `yes`/`null` words, which writers must
quote or place right), poses with rpy or quaternion, funnels with default and random
fields, regions, stateful objects with `initial`. Action and slot labels come from one
small pool per scene, so the affordance graph has edges to test.

    from strategies import scenes
    @given(scenes())
    def test_something(scene): ...
"""

from __future__ import annotations

import dataclasses
import math

from hypothesis import strategies as st

from afford.robots import known_robots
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

# Words that a careless writer would get wrong: DSL keywords and units, YAML 1.1 booleans
# and null. All are valid identifiers.
TRICKY_NAMES = (
    "afford", "scene", "units", "robot", "object", "slot", "state", "initial", "actions",
    "approach", "region", "point", "axis", "radius", "depth", "center", "size", "at", "rpy",
    "quaternion", "arm", "m", "cm", "mm", "deg", "rad", "length", "angle",
    "yes", "no", "on", "off", "true", "False", "null", "Null", "y", "n", "e5", "inf", "nan",
)

identifiers = st.one_of(
    st.from_regex(r"[A-Za-z][A-Za-z0-9_]{0,11}", fullmatch=True),
    st.sampled_from(TRICKY_NAMES),
    st.from_regex(r"[A-Za-z][A-Za-z0-9_]{63}", fullmatch=True),  # the longest allowed
)

coordinates = st.one_of(
    st.floats(min_value=-5.0, max_value=5.0, allow_nan=False, allow_infinity=False),
    st.integers(min_value=-3, max_value=3).map(float),
    st.sampled_from([0.1, -0.05, 1e-7, 123456.789, 1e-300]),
)
positive = st.one_of(
    st.floats(min_value=1e-6, max_value=5.0, allow_nan=False, allow_infinity=False),
    st.sampled_from([0.1, 0.4, 1.0, 1e-5]),
)
angles = st.floats(min_value=-math.pi, max_value=math.pi, allow_nan=False, allow_infinity=False)
vec3 = st.tuples(coordinates, coordinates, coordinates)


def _normalise(v: tuple[float, ...]) -> tuple[float, ...]:
    # The validator's normalisation (afford.scene.validate, approach.axis).
    norm = math.sqrt(sum(a * a for a in v))
    return tuple(a / norm for a in v)


def _unit_axis(v: tuple[float, float, float]) -> tuple[float, float, float] | None:
    """A unit vector that the validator's normalisation leaves unchanged, or None.

    Normalising twice can move a component by one ulp; such an axis could not round-trip
    through any text, so it is not a model the validator could produce and re-produce.
    """
    if math.sqrt(sum(a * a for a in v)) < 1e-3:
        return None
    u = _normalise(v)
    return u if _normalise(u) == u else None  # type: ignore[return-value]


axes = st.one_of(
    st.sampled_from([DEFAULT_AXIS, (1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.6, 0.8, 0.0), (0.0, 0.6, -0.8)]),
    st.tuples(coordinates, coordinates, coordinates).map(_unit_axis).filter(lambda u: u is not None),
)


@st.composite
def poses(draw) -> Pose:
    kind = draw(st.sampled_from(["identity", "position", "rpy", "quaternion"]))
    if kind == "identity":
        return Pose()
    position = draw(vec3)
    if kind == "rpy":
        return Pose(position=position, rpy=draw(st.tuples(angles, angles, angles)))
    if kind == "quaternion":
        q = draw(st.tuples(coordinates, coordinates, coordinates, coordinates).filter(lambda q: math.hypot(*q) > 1e-3))
        return Pose(position=position, quaternion=q)
    return Pose(position=position)


@st.composite
def funnels(draw) -> Funnel:
    return Funnel(
        point=draw(st.one_of(st.just(DEFAULT_POINT), vec3)),
        axis=draw(axes),
        radius=draw(st.one_of(st.just(DEFAULT_RADIUS), positive)),
        depth=draw(st.one_of(st.just(DEFAULT_DEPTH), positive)),
    )


regions = st.builds(Region, center=vec3, size=st.tuples(positive, positive, positive))


@st.composite
def slots_for(draw, labels: list[str]) -> tuple[Slot, ...]:
    """One slot per label: bare, with a funnel, or with a region."""
    out = []
    for label in labels:
        kind = draw(st.sampled_from(["bare", "approach", "region"]))
        if kind == "approach":
            out.append(Slot(label, approach=draw(funnels())))
        elif kind == "region":
            out.append(Slot(label, region=draw(regions)))
        else:
            out.append(Slot(label))
    return tuple(out)


def _subset(pool: list[str], max_size: int):
    return st.lists(st.sampled_from(pool), unique=True, max_size=max_size) if pool else st.just([])


@st.composite
def scene_objects(draw, name: str, pool: list[str]) -> SceneObject:
    pose = draw(poses())
    actions = tuple(draw(_subset(pool, 3)))
    if not draw(st.booleans()):
        return SceneObject(name, pose=pose, actions=actions, slots=draw(slots_for(draw(_subset(pool, 3)))))
    # Stateful: shared slots and each state's slots never repeat a label (the validator's rule).
    shared = draw(_subset(pool, 2))
    rest = [p for p in pool if p not in shared]
    state_names = draw(st.lists(identifiers, min_size=1, max_size=3, unique=True))
    states = tuple(
        ObjectState(s, actions=tuple(draw(_subset(pool, 2))),
                    slots=draw(_with_effects(draw(slots_for(draw(_subset(rest, 2)))), state_names)))
        for s in state_names
    )
    return SceneObject(
        name, pose=pose, actions=actions, slots=draw(_with_effects(draw(slots_for(shared)), state_names)),
        states=states, initial=draw(st.sampled_from(state_names)),
    )


@st.composite
def _with_effects(draw, slots: tuple[Slot, ...], state_names: list[str]) -> tuple[Slot, ...]:
    """Some slots of a stateful object say which state the object is in once done (`becomes`)."""
    effect = st.one_of(st.none(), st.sampled_from(state_names))
    return tuple(dataclasses.replace(s, becomes=draw(effect)) for s in slots)


urdf_names = st.from_regex(r"[A-Za-z_][A-Za-z0-9_-]{0,20}", fullmatch=True)


@st.composite
def robot_models(draw, kinds: tuple[str, ...] = ("baxter", "known", "urdf")) -> dict:
    """A robot's name and model fields: Baxter's arm, another known robot, or a URDF robot."""
    kind = draw(st.sampled_from(kinds))
    if kind == "baxter":
        return {"name": "baxter", "arm": draw(st.sampled_from(["left", "right"]))}
    if kind == "known":
        return {"name": draw(st.sampled_from([r for r in known_robots() if r != "baxter"])), "arm": ""}
    joints = draw(st.none() | st.lists(urdf_names, min_size=1, max_size=7, unique=True).map(tuple))
    offset = draw(st.tuples(*[st.floats(-1, 1, allow_nan=False)] * 3))
    return {"name": draw(identifiers.filter(lambda n: n not in known_robots())), "arm": "",
            "urdf": draw(st.sampled_from(["arm.urdf", "arms/my arm.urdf"])), "tool": draw(urdf_names),
            "joints": joints, "tool_offset": offset}


@st.composite
def scenes(draw, max_objects: int = 4, robots: st.SearchStrategy[dict] | None = None) -> Scene:
    """A random valid scene model, as `afford.scene.validate.build_scene` would return it.

    robots: the robot's name and model fields (default `robot_models()`: any kind).
    """
    pool = draw(st.lists(identifiers, min_size=1, max_size=6, unique=True))
    actions = draw(st.lists(st.sampled_from(pool), min_size=1, max_size=3, unique=True))
    robot = Robot(
        actions=tuple(actions),
        contact=tuple(draw(_subset(actions, 2))),  # robot actions that touch without carrying
        **draw(robot_models() if robots is None else robots),
    )
    names = draw(st.lists(identifiers.filter(lambda n: n != robot.name), max_size=max_objects, unique=True))
    objects = tuple(draw(scene_objects(n, pool)) for n in names)
    return Scene(name=draw(identifiers), robot=robot, objects=objects)
