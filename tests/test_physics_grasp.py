"""Grasps in the physics world hold by contact alone: what holds, what must not (Baxter, Panda; MuJoCo).

A scripted hand (the IK's step towards a target each 10 ms) approaches from above, closes,
lifts and holds; no weld anywhere, so a lifted object is one the fingers squeeze.
"""

from __future__ import annotations

import numpy as np
import pytest

import afford
from afford.physics.robot_description import description_for
from afford.physics.step import PhysicsArm
from afford.physics.world import build_world

SCENE = """afford 1
scene grasps
physics ground %(table)s
robot %(robot)s { actions [grasp] }
object lid at (%(lid)s, %(table)s) {
  shape cylinder radius 0.02 height 0.08 offset (0, 0, 0.04)
  mass 0.15
  slot grasp approach point (0, 0, 0.04)
}
object crate at (%(crate)s, %(table)s) {
  shape cylinder radius %(wide)s height 0.08 offset (0, 0, 0.04)
  mass 0.15
  slot grasp approach point (0, 0, 0.04)
}
"""
# each robot's table (its base frame), the lid and a crate wider than its open fingers (x, y)
ROBOTS = {
    "baxter": {"arm": "left", "table": -0.05, "lid": (0.70, -0.05), "crate": (0.62, 0.25), "wide": 0.035},
    # the Panda's fingers open to 80 mm; its base on the table
    "panda": {"arm": None, "table": 0.0, "lid": (0.50, 0.0), "crate": (0.45, 0.20), "wide": 0.045},
}
LIFT = 0.15  # [m] above the grasp
TRIALS = 6  # jittered by ±1 cm in x, y and ±0.5 rad in yaw
GRIP = 0.04  # [m] the grasp point above the object's base


@pytest.fixture(scope="module", params=sorted(ROBOTS))
def rig(request):
    from afford.ik import ArmIK

    r = ROBOTS[request.param]
    text = SCENE % {"robot": request.param, "table": r["table"], "wide": r["wide"],
                    "lid": ", ".join(map(str, r["lid"])), "crate": ", ".join(map(str, r["crate"]))}
    scene = afford.loads_scene(text, "grasps.afford")[0]
    ik = ArmIK(r["arm"] or "left", robot=request.param)
    arm = PhysicsArm(build_world(scene, description_for(request.param, r["arm"])), ik.q_neutral)
    return arm, ik, r


def _pick(rig, name, start, close=True, release_at_top=False):
    """Approach `name` at `start` from above, close (or not), lift, hold: its z at each phase's end."""
    arm, ik, _ = rig
    arm.reset()
    q = ik.q_neutral.copy()
    grip = np.asarray(start) + [0, 0, GRIP]
    z = {}

    def go(target, g, seconds):
        nonlocal q
        for _ in range(int(round(seconds / 0.01))):
            q = ik.step(q, target, dt=0.01)
            m = arm.step(q, g)
        return m

    g = 1.0 if close else 0.0
    go(grip + [0, 0, 0.12], 0.0, 1.5)
    go(grip, 0.0, 1.2)
    go(grip, g, 0.6)  # the fingers close at their speed and clamp before the lift
    m = go(grip + [0, 0, LIFT], g, 1.5)
    held = m.tool - m.poses[name][:3, 3]
    m = go(grip + [0, 0, LIFT], g, 1.0)
    z["lifted"] = m.poses[name][2, 3]
    z["slip"] = float(np.linalg.norm(m.tool - m.poses[name][:3, 3] - held))  # over the hold
    if release_at_top:
        m = go(grip + [0, 0, LIFT], 0.0, 1.5)
        z["released"] = m.poses[name][2, 3]
    return z


def _at(rig, name):
    r = rig[2]
    return np.array([*r[name], r["table"]])


def test_a_grasp_holds_over_jittered_trials(rig):
    rng = np.random.default_rng(7)
    held = 0
    table = rig[2]["table"]
    for _ in range(TRIALS):
        start = _at(rig, "lid") + [*rng.uniform(-0.01, 0.01, 2), 0.0]
        z = _pick_jittered(rig, "lid", start, rng.uniform(-0.5, 0.5))
        held += z["lifted"] - table > LIFT - 0.02 and z["slip"] < 0.002
    assert held == TRIALS


def _pick_jittered(rig, name, start, yaw, **kw):
    arm = rig[0]
    original = arm.reset

    def reset(q0=None):
        original(q0)
        arm.place(name, start, yaw)

    arm.reset = reset
    try:
        return _pick(rig, name, start, **kw)
    finally:
        del arm.reset


def test_with_the_gripper_never_closed_the_object_stays_on_the_table(rig):
    z = _pick_jittered(rig, "lid", _at(rig, "lid"), 0.0, close=False)
    assert abs(z["lifted"] - rig[2]["table"]) < 0.005


def test_released_in_the_air_it_falls_back_to_the_table(rig):
    table = rig[2]["table"]
    z = _pick_jittered(rig, "lid", _at(rig, "lid"), 0.3, release_at_top=True)
    assert z["lifted"] - table > LIFT - 0.02  # it was up
    # and it came down: upright, or fallen over (its base's centre then at its radius, 2 cm, up)
    assert -0.005 < z["released"] - table < 0.025


def test_an_object_wider_than_the_gripper_opens_is_not_carried(rig):
    z = _pick_jittered(rig, "crate", _at(rig, "crate"), 0.0)
    # on the table: upright, or pushed over (its base's centre then at most its radius up)
    assert z["lifted"] - rig[2]["table"] < rig[2]["wide"] + 0.005
