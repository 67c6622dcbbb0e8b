"""The run-time supervisor: machine from the spec, events, intention, fixtures, safety.

A point-mass stand-in replaces the Baxter IK here (joints 0-2 are the end effector's
position), so these tests exercise the supervisor's logic alone; tests/test_simulate.py
runs the real IK.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import afford
from afford.errors import DataError, InputError
from afford.runtime import Event, GeometricIntent, IntentSource, Supervisor
from afford.spec.supervisor_spec import parse_spec


class PointIK:
    """Joints 0-2 are x, y, z [m]; each moves at most vmax·dt towards the target."""

    joint_names = tuple(f"j{i}" for i in range(7))
    lower, upper = np.full(7, -5.0), np.full(7, 5.0)
    vmax = np.full(7, 2.0)
    q_neutral = np.array([0.55, 0.10, 0.20, 0, 0, 0, 0])

    def fk(self, q):
        return np.array(q[:3], dtype=float), np.eye(3)

    def step(self, q, p_target, R_target=None, dt=0.01, rows=None, axis=None):
        q = np.array(q, dtype=float)
        q[:3] += np.clip(np.asarray(p_target) - q[:3], -self.vmax[:3] * dt, self.vmax[:3] * dt)
        return q


def test_the_stand_ins_are_ik_backends() -> None:
    from afford.ik.backend import IKBackend

    backends: list[IKBackend] = [PointIK(), UnsafeIK()]  # `make lint`'s mypy checks them statically
    assert all(isinstance(b, IKBackend) for b in backends)

    class NoStep:
        lower = upper = vmax = q_neutral = np.zeros(7)

        def fk(self, q):
            return np.zeros(3), np.eye(3)

    assert not isinstance(NoStep(), IKBackend)


@pytest.fixture(scope="module")
def kitchen(kitchen_spec):
    scene = afford.load_scene("scenes/kitchen.yaml")
    compiled = afford.compile_supervisor(afford.build_graph(scene), scene).to_dict()
    assert compiled == kitchen_spec  # (the session's spec is the scene's, compiled as here)
    return kitchen_spec


def path(*legs):
    """Hand samples at 100 Hz: legs of (to [m], duration [s], gripper), linear in between."""
    x = np.array(PointIK.q_neutral[:3])
    out = []
    for to, dur, g in legs:
        to = np.asarray(to, dtype=float)
        n = max(1, int(round(dur / 0.01)))
        for i in range(1, n + 1):
            out.append((x + (to - x) * i / n, g))
        x = to
    return out


def run(sup, samples, **kw):
    results = [sup.step(i * 0.01, x, g, **kw) for i, (x, g) in enumerate(samples)]
    return results, [s for _, s in sup.entered]


LID_ABOVE, LID_GRASP = [0.70, -0.05, 0.30], [0.70, -0.05, -0.01]
POT_ABOVE, POT_COVER = [0.80, 0.25, 0.34], [0.80, 0.25, 0.11]  # the lid's origin 4 cm below


def kitchen_task():
    return path(
        (LID_ABOVE, 1.0, 0), ([0.72, -0.04, 0.02], 1.0, 0), (LID_GRASP, 0.3, 0), (LID_GRASP, 0.2, 0),
        (LID_GRASP, 0.2, 1), (LID_ABOVE, 1.0, 1), (POT_ABOVE, 1.0, 1), (POT_COVER, 1.0, 1),
        (POT_COVER, 0.2, 1), (POT_COVER, 0.2, 0), ([0.80, 0.25, 0.45], 0.5, 0),
        ([0.55, 0.10, 0.20], 1.0, 0),
    )


def test_kitchen_sequence_with_the_geometric_intent(kitchen):
    sup = Supervisor(kitchen, ik=PointIK())
    results, states = run(sup, kitchen_task())
    assert states == ["FREE_MOTION", "ACTION(lid)", "FREE_MOTION(lid)", "INTERACTION(lid, pot)",
                      "FREE_MOTION(lid)", "FREE_MOTION"]
    assert sup.refused == 0
    # in ACTION(lid) the constrained reference ends on the axis at the grasp point
    in_action = [r for r in results if r.state == "ACTION(lid)"]
    assert np.allclose(in_action[-1].constrained, LID_GRASP, atol=1e-9)
    # the lid's origin (4 cm under the gripper at the grasp) is the controlled point: the
    # gripper's constrained reference ends 4 cm above the pot's cover point
    in_cover = [r for r in results if r.state == "INTERACTION(lid, pot)"]
    assert np.allclose(in_cover[-1].constrained, POT_COVER, atol=1e-6)
    assert np.allclose(sup.held_offset, 0.0)  # released
    dones = [e for r in results for e in r.events if e.trigger == "done"]
    assert [e.reason for e in dones] == ["complete"]


def released_lid(sup, samples):
    """Run `samples`; the tick that let go of the lid and the grasp offset held until then."""
    offset, release = None, None
    for i, (x, g) in enumerate(samples):
        r = sup.step(i * 0.01, x, g)
        if sup.state == "FREE_MOTION(lid)":
            offset = sup.held_offset.copy()
        if any(e.trigger == "release" and e.applied for e in r.events):
            release = r
    return release, offset


def test_the_supervisor_puts_a_released_object_down_where_it_was_let_go(kitchen):
    sup = Supervisor(kitchen, ik=PointIK())
    nominal = sup.objects["lid"].copy()
    grasp_point = sup.candidates()["lid"].goal
    release, offset = released_lid(sup, kitchen_task())
    assert release is not None and not np.allclose(offset, 0.0)
    # where the gripper was after the command of the tick that opened it, minus the grasp offset
    assert np.allclose(sup.objects["lid"], release.ee - offset, atol=1e-12)
    assert np.linalg.norm(sup.objects["lid"] - nominal) > 0.1  # on the pot now, not where it started
    # the lid's own fixtures moved with it: its grasp point is offered there from now on
    assert np.allclose(sup.candidates()["lid"].goal - grasp_point, sup.objects["lid"] - nominal, atol=1e-9)


def test_put_down_off_leaves_the_poses_to_the_caller(kitchen):
    sup = Supervisor(kitchen, ik=PointIK(), put_down=False)
    nominal = sup.objects["lid"].copy()
    release, _ = released_lid(sup, kitchen_task())
    assert release is not None and np.array_equal(sup.objects["lid"], nominal)


def test_a_release_fired_by_hand_puts_the_object_down_at_once(kitchen):
    sup = Supervisor(kitchen, ik=PointIK())
    sup.machine.set_state("FREE_MOTION(lid)", sup.model)
    sup.held_offset = np.array([0.0, 0.0, 0.04])
    assert sup.fire(Event("release"), 0.5).applied
    assert np.allclose(sup.objects["lid"], sup.ee - [0.0, 0.0, 0.04])
    sup.reset()
    assert not np.allclose(sup.objects["lid"], sup.ee - [0.0, 0.0, 0.04])  # reset: the nominal pose again


def test_the_snapshot_is_the_last_good_tick_and_cannot_change_the_supervisor(kitchen):
    sup = Supervisor(kitchen, ik=PointIK())
    r = sup.step(0.0, [0.6, 0.1, 0.2], 1, intent="lid")
    snap = sup.snapshot()
    assert (snap.state, snap.closed, snap.intent, snap.constraint) == (r.state, True, "lid", sup.constraint)
    assert np.array_equal(snap.reference, r.reference) and np.array_equal(snap.ee, r.ee)
    with pytest.raises(ValueError):
        snap.ee[0] = 9.0
    sup.step(0.01, [math.nan, 0.0, 0.0], 0)  # a bad sample changes nothing
    after = sup.snapshot()
    assert after.closed and after.intent == "lid" and np.array_equal(after.reference, r.reference)
    assert np.array_equal(sup.ee, r.ee)


def test_a_ticks_arrays_are_read_only_and_a_reused_hand_buffer_changes_nothing(kitchen):
    sup = Supervisor(kitchen, ik=PointIK())
    hand = np.array([0.6, 0.1, 0.2])
    r = sup.step(0.0, hand, 0)
    hand[:] = 0.9  # a tracker writing its next sample into the same buffer
    assert np.array_equal(r.reference, [0.6, 0.1, 0.2]) and np.array_equal(sup.snapshot().reference, [0.6, 0.1, 0.2])
    for a in (r.q, r.ee, r.reference, sup.q, sup.ee):
        with pytest.raises(ValueError):
            a[0] = 1.0


def test_constraint_acts_in_action_states_only(kitchen):
    sup = Supervisor(kitchen, ik=PointIK())
    shaped = {"free_motion": 0, "holding": 0, "action": 0, "interaction": 0}
    for r in run(sup, kitchen_task())[0]:
        shaped[sup.spec.kind_of(r.state)] += not np.array_equal(r.constrained, r.reference)
    # the "only": free motion passes the reference through untouched...
    assert shaped["free_motion"] == 0 and shaped["holding"] == 0
    # ...and the funnel does shape it (the task enters ACTION(lid) off its axis)
    assert shaped["action"] > 0


def test_no_fixture_runs_the_machine_but_passes_the_reference(kitchen):
    sup = Supervisor(kitchen, ik=PointIK(), fixtures=False)
    task = path((LID_ABOVE, 1.0, 0), ([0.72, -0.04, -0.01], 1.0, 0), ([0.72, -0.04, -0.01], 0.3, 0),
                ([0.72, -0.04, -0.01], 0.2, 1))
    results, states = run(sup, task)
    assert "ACTION(lid)" in states
    assert all(np.array_equal(r.constrained, r.reference) for r in results)


def test_wrong_goal_is_left_and_the_right_one_taken(kitchen):
    sup = Supervisor(kitchen, ik=PointIK())
    # the caller (a classifier) says scoop at the start; the operator heads for the lid
    first = sup.step(0.0, PointIK.q_neutral[:3], 0, intent="scoop")
    assert first.state == "ACTION(scoop)" and first.events == (Event("intend", "scoop"),)
    results, states = run(sup, path((LID_ABOVE, 1.0, 0), (LID_GRASP, 1.0, 0)))
    assert states[:4] == ["FREE_MOTION", "ACTION(scoop)", "FREE_MOTION", "ACTION(lid)"]
    leave = [e for r in results for e in r.events if e.trigger == "leave"]
    assert len(leave) == 1


def test_leaving_the_funnel_laterally(kitchen):
    sup = Supervisor(kitchen, ik=PointIK())
    _, states = run(sup, path((LID_ABOVE, 1.0, 0), ([0.70, -0.05, 0.15], 0.5, 0),
                              ([0.70, -0.30, 0.15], 0.5, 0)))
    assert states == ["FREE_MOTION", "ACTION(lid)", "FREE_MOTION"]
    assert sup.constraint is None


def test_events_the_state_does_not_allow_are_refused(kitchen):
    sup = Supervisor(kitchen, ik=PointIK())
    r = sup.step(0.0, [0.6, 0.0, 0.3], 0, intent="pot")  # pot takes no grasp: not from FREE_MOTION
    assert r.state == "FREE_MOTION" and not r.events[0].applied and sup.refused == 1
    ev = sup.fire(Event("grasp"), 0.01)
    assert not ev.applied and sup.refused == 2 and sup.state == "FREE_MOTION"
    # closing the gripper far from the grasp point, in ACTION(lid): no grasp, and a reason
    sup.step(0.02, [0.6, 0.0, 0.3], 0, intent="lid")
    r = sup.step(0.03, [0.75, -0.05, 0.3], 1)
    assert r.state == "ACTION(lid)" and not any(e.trigger == "grasp" and e.applied for e in r.events)
    (ev,) = r.events
    assert ev.trigger == "grasp" and ev.target == "lid" and "outside its capture zone (3.0 cm)" in ev.reason


def test_observed_pose_moves_the_funnel(kitchen):
    sup = Supervisor(kitchen, ik=PointIK())
    sup.step(0.0, [0.6, 0.0, 0.3], 0, poses={"lid": [0.60, 0.05, -0.05]}, intent="lid")
    r = sup.step(0.01, [0.62, 0.05, -0.01], 0)  # z = 0 of the moved funnel: onto its point
    assert r.state == "ACTION(lid)"
    assert np.allclose(r.constrained, [0.60, 0.05, -0.01], atol=1e-9)
    assert np.allclose(sup.objects["lid"], [0.60, 0.05, -0.05])
    tilted = np.eye(4)
    tilted[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]  # lid on its side: axis along -y
    tilted[:3, 3] = [0.6, 0.05, 0.1]
    sup.update_poses({"lid": tilted})
    assert np.allclose(sup.constraint.axis, [0, -1, 0]) and np.allclose(sup.constraint.point, [0.6, 0.01, 0.1])
    with pytest.raises(InputError):
        sup.update_poses({"table": [0, 0, 0]})


def test_region_interaction_locks_to_the_box(kitchen):
    sup = Supervisor(kitchen, ik=PointIK())
    scoop_grasp = [0.65, 0.35, -0.02]
    run(sup, path(([0.65, 0.35, 0.25], 1.0, 0), (scoop_grasp, 1.0, 0), (scoop_grasp, 0.2, 0),
                  (scoop_grasp, 0.1, 1), ([0.60, 0.40, 0.30], 1.0, 1)))
    assert sup.state == "FREE_MOTION(scoop)"
    # towards the region (centre 0.11 m up; the scoop's origin is 3 cm under the gripper)
    results, _ = run(sup, path(([0.80, 0.25, 0.20], 0.6, 1), ([0.86, 0.25, 0.14], 0.3, 1)))
    assert sup.state == "INTERACTION(scoop, pot)"
    box = sup.constraint
    assert all(box.at_goal(r.constrained, 1e-9) for r in results if r.state == sup.state)
    r = sup.step(10.0, [0.95, 0.25, 0.14], 1)  # beyond the box: held at its wall
    assert math.isclose(r.constrained[0], 0.80 + 0.06, abs_tol=1e-9)
    r = sup.step(10.01, [1.2, 0.25, 0.14], 1)  # far beyond the margin: done (left)
    assert r.state == "FREE_MOTION(scoop)" and r.events[0].reason == "left"


def test_opening_away_from_the_goal_abandons_the_interaction(kitchen):
    sup = Supervisor(kitchen, ik=PointIK())
    run(sup, path((LID_ABOVE, 1.0, 0), (LID_GRASP, 1.0, 0), (LID_GRASP, 0.2, 0), (LID_GRASP, 0.1, 1),
                  (POT_ABOVE, 1.0, 1), ([0.8, 0.25, 0.25], 0.5, 1)))
    assert sup.state == "INTERACTION(lid, pot)"
    r = sup.step(5.0, [0.8, 0.25, 0.25], 0)
    assert r.state == "FREE_MOTION(lid)" and r.events[0].reason == "abandoned"
    r = sup.step(5.01, [0.8, 0.25, 0.25], 0)
    assert r.state == "FREE_MOTION" and r.events[0].trigger == "release"


def test_a_bad_sample_holds_the_last_command(kitchen):
    sup = Supervisor(kitchen, ik=PointIK())
    good = sup.step(0.0, [0.6, 0.1, 0.2], 0)
    for bad in ([math.nan, 0, 0], [0, 0], [0.6, math.inf, 0.2]):
        r = sup.step(0.01, bad, 0)
        assert r.hold and np.array_equal(r.q, good.q) and r.state == good.state
        assert all(np.isfinite(r.reference)) and all(np.isfinite(r.constrained))
    assert sup.step(0.02, [0.6, 0.1, 0.2], math.nan).hold


class UnsafeIK(PointIK):
    def step(self, q, p_target, R_target=None, dt=0.01, rows=None, axis=None):
        return np.full(7, math.nan)


def test_an_unsafe_ik_output_never_leaves(kitchen):
    sup = Supervisor(kitchen, ik=UnsafeIK())
    r = sup.step(0.0, [0.6, 0.1, 0.2], 0)
    assert r.hold is False and np.array_equal(r.q, PointIK.q_neutral)
    assert any(e.trigger == "hold" for e in r.events) and sup.holds == 1


class Scripted:
    """An IntentSource that names a fixed target from a given time on."""

    def __init__(self, t0, target):
        self.t0, self.target, self.calls = t0, target, 0

    def reset(self):
        self.calls = 0

    def update(self, t, position, objects, allowed):
        self.calls += 1
        assert isinstance(allowed, frozenset) and set(objects) == {"pot", "lid", "scoop"}
        return self.target if t >= self.t0 and self.target in allowed else None


def test_a_pluggable_source_is_called_every_tick(kitchen):
    src = Scripted(0.05, "lid")
    assert isinstance(src, IntentSource)
    sup = Supervisor(kitchen, ik=PointIK(), intent=src)
    results, states = run(sup, path(([0.6, 0.1, 0.2], 0.1, 0)))
    assert src.calls == len(results) and states == ["FREE_MOTION", "ACTION(lid)"]
    assert results[5].intent == "lid" and results[4].intent is None


def test_geometric_intent_needs_heading_in():
    g = GeometricIntent()
    objects = {"lid": np.array([0.7, 0.0, 0.0])}
    allowed = frozenset({"lid"})
    # inside the default funnel but moving up: no intention; moving down: the lid
    assert [g.update(i * 0.01, [0.7, 0.0, 0.2 + 0.003 * i], objects, allowed) for i in range(10)][-1] is None
    g.reset()
    assert [g.update(i * 0.01, [0.7, 0.0, 0.3 - 0.003 * i], objects, allowed) for i in range(10)][-1] == "lid"
    assert g.update(1.0, [0.7, 0.0, 0.1], objects, frozenset()) is None


def test_malformed_specs_are_data_errors(kitchen):
    broken = dict(kitchen, initial="NOWHERE")
    with pytest.raises(DataError, match="initial"):
        parse_spec(broken)
    broken = dict(kitchen, transitions=[{"trigger": "jump", "source": "FREE_MOTION", "dest": "FREE_MOTION"}])
    with pytest.raises(DataError, match="trigger"):
        parse_spec(broken)
    states = kitchen["states"] + [kitchen["states"][0]]
    with pytest.raises(DataError, match="twice"):
        parse_spec(dict(kitchen, states=states))


def test_names_are_data_not_code(kitchen):
    spec = {"format": 1, "initial": "FREE_MOTION", "objects": [], "states": [
        {"name": "FREE_MOTION", "kind": "free_motion"},
        {"name": "ACTION(__import__('os').system('x'))", "kind": "action",
         "target": "__import__('os').system('x')", "constraint": None}],
        "transitions": [{"trigger": "intend", "source": "FREE_MOTION",
                         "dest": "ACTION(__import__('os').system('x'))",
                         "target": "__import__('os').system('x')"}]}
    sup = Supervisor(spec, ik=PointIK())
    r = sup.step(0.0, [0.6, 0, 0.2], 0, intent="__import__('os').system('x')")
    assert r.state == "ACTION(__import__('os').system('x'))"


def test_the_spec_comes_from_any_artefact(kitchen):
    from afford.runtime import load_spec

    for path in ("generated/kitchen/supervisor.json", "generated/kitchen/supervisor.py",
                 "scenes/kitchen.yaml"):
        spec = load_spec(path)
        assert spec["states"] == kitchen["states"] and spec["transitions"] == kitchen["transitions"]
    sup = Supervisor.from_scene("generated/kitchen/supervisor.py", ik=PointIK())
    assert sup.state == "FREE_MOTION" and sup.arm == "left"
    with pytest.raises(DataError):
        load_spec("scenes/no_such_scene.yaml")


EVENTS = st.sampled_from([("intend", "lid"), ("intend", "scoop"), ("intend", "pot"),
                          ("grasp", None), ("leave", None), ("release", None), ("done", None)])


@settings(max_examples=60, deadline=None)
@given(seq=st.lists(EVENTS, max_size=25))
def test_the_machine_only_takes_the_graphs_transitions(kitchen, seq):
    sup = Supervisor(kitchen, ik=PointIK())
    allowed = {(t["source"], t["trigger"], t.get("target")): t["dest"] for t in kitchen["transitions"]}
    refused = 0
    for trigger, target in seq:
        before = sup.state
        ev = sup.fire(Event(trigger, target), 0.0)
        key = (before, trigger, target)
        if ev.applied:
            assert allowed[key] == sup.state
        else:
            refused += 1
            assert key not in allowed and sup.state == before
    assert sup.refused == refused


class Recording:
    """An IntentSource that keeps where it was told each node is, tick by tick."""

    def __init__(self):
        self.seen: list[dict[str, np.ndarray]] = []

    def reset(self):
        self.seen = []

    def update(self, t, position, objects, allowed):
        self.seen.append({n: np.array(objects[n]) for n in objects})
        return None


def test_the_intention_sees_each_offered_node_at_its_slots_goal_and_the_others_at_their_origin(kitchen):
    """Free: the lid and the scoop at their grasp funnels' points (4 and 3 cm above them), the pot,
    not offered, at its origin. Holding the lid: the pot at its cover funnel's point moved by
    where the hand holds the lid, which is where the hand must go to cover it."""
    src = Recording()
    sup = Supervisor(kitchen, ik=PointIK(), intent=src)
    origin = {n: np.array(p) for n, p in sup.objects.items()}
    sup.step(0.0, [0.6, 0.1, 0.2], 0)
    seen = src.seen[-1]
    np.testing.assert_allclose(seen["lid"], origin["lid"] + [0, 0, 0.04])
    np.testing.assert_allclose(seen["scoop"], origin["scoop"] + [0, 0, 0.03])
    np.testing.assert_allclose(seen["pot"], origin["pot"])
    grasp = origin["lid"] + [0, 0, 0.04]
    sup.step(0.01, grasp, 0, intent="lid")
    sup.fire(afford.runtime.Event("grasp"), 0.02)
    assert sup.state == "FREE_MOTION(lid)"
    sup.step(0.03, grasp, 1)
    seen = src.seen[-1]
    np.testing.assert_allclose(seen["pot"], origin["pot"] + [0, 0, 0.12] + sup.held_offset, atol=1e-9)
