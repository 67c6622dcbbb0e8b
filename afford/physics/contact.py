"""The contact and solver settings every physics world uses (why: docs/physics.md)."""

from __future__ import annotations

from typing import Any

TIMESTEP = 0.002  # [s]: 500 Hz physics under the 100 Hz control
CONDIM = 4  # sliding and torsional friction: a squeezed object does not spin about the grip axis
FRICTION = (1.0, 0.005, 0.0001)  # sliding, torsional, rolling
SOLREF = (0.005, 1.0)  # [s, damping ratio]: stiffer than MuJoCo's 0.02 s, so a hard push sinks in mm, not cm
IMPRATIO = 10.0  # frictional over normal impedance: less creep of a held object
ARMATURE = 0.1  # [kg·m²] rotor inertia on each arm joint: steadies the position servos
DEFAULT_DENSITY = 500.0  # [kg/m³] an object without `mass`: wood, a filled plastic box
ROBOT_GROUP, OBJECT_GROUP = 1, 2  # collision bits: robot parts touch objects and ground, not one another


def apply_options(spec: Any) -> None:
    """The solver options: implicit-fast integration, elliptic friction cones, 2 ms steps."""
    import mujoco

    spec.option.timestep = TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = IMPRATIO


def robot_geom(geom: Any) -> None:
    """A robot geom collides with objects and the ground, never with the robot itself."""
    _contact(geom, ROBOT_GROUP, OBJECT_GROUP)


def object_geom(geom: Any) -> None:
    """An object geom (or the ground) collides with the robot and every other object."""
    _contact(geom, OBJECT_GROUP | ROBOT_GROUP, OBJECT_GROUP | ROBOT_GROUP)


def _contact(geom: Any, contype: int, conaffinity: int) -> None:
    geom.contype, geom.conaffinity = contype, conaffinity
    geom.condim = CONDIM
    geom.friction = FRICTION
    geom.solref = SOLREF
