"""Issue 10: object states at run time, contact actions, why nothing happens, input ranges.

The supervisor runs on a point-mass stand-in for the IK here (as in test_runtime.py), so
these tests exercise its logic; test_world_e2e.py drives the real commands end to end.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from strategies import robot_models, scenes
from test_runtime import PointIK, path, run

import afford
from afford.errors import DataError, InputError, SceneError
from afford.runtime import Supervisor
from afford.scene.reader import parse_text
from afford.scene.validate import build_scene
from afford.scene.writers import to_afford, to_yaml
from afford.sim.observed_states import read_observed_states
from afford.sim.operator_csv import read_operator


def spec_of(path_or_text: str, name: str = "t.yaml") -> dict:
    if "\n" in path_or_text:
        scene, _ = build_scene(parse_text(path_or_text, name), name)
    else:
        scene = afford.load_scene(path_or_text)
    return afford.compile_supervisor(afford.build_graph(scene), scene).to_dict()


def errors_of(text: str, name: str) -> list[str]:
    with pytest.raises(SceneError) as err:
        build_scene(parse_text(text, name), name)
    return [f"{d.span.line}:{d.span.col} {d.message}" for d in err.value.diagnostics]


DRAWER = """afford: 1
scene: d
robot: {name: baxter, actions: [grasp, pull], contact: [pull]}
objects:
  - name: drawer
    initial: closed
    states:
      closed:
        slots:
          - {name: pull, becomes: open}
      open:
        slots: [pull]
"""


# -- the scene syntax and its errors ------------------------------------------------------

def test_effect_on_a_stateless_object_is_an_error_at_its_position() -> None:
    text = DRAWER.replace("  - name: drawer\n    initial: closed\n    states:\n      closed:\n        slots:\n"
                          "          - {name: pull, becomes: open}\n      open:\n        slots: [pull]\n",
                          "  - name: drawer\n    slots:\n      - {name: pull, becomes: open}\n")
    (msg,) = errors_of(text, "d.yaml")
    assert msg.startswith("7:31 object 'drawer': slot 'pull' has 'becomes: open' but object 'drawer' has no states")


def test_effect_naming_an_unknown_state_suggests_the_right_one() -> None:
    (msg,) = errors_of(DRAWER.replace("becomes: open", "becomes: opne"), "d.yaml")
    assert msg == ("10:35 object 'drawer': slot 'pull' becomes 'opne', which is not one of its states "
                   "(closed, open); did you mean 'open'?")


def test_contact_action_must_be_a_robot_action() -> None:
    (msg,) = errors_of(DRAWER.replace("contact: [pull]", "contact: [push]"), "d.yaml")
    assert msg.startswith("3:57 robot.contact: 'push' is not one of robot.actions (grasp, pull)")


def test_dsl_effect_errors_at_line_and_column() -> None:
    text = ("afford 1\nscene s\nrobot baxter { actions [press] contact [press] }\n"
            "object button { slot press becomes down }\n")
    (msg,) = errors_of(text, "b.afford")
    assert msg.startswith("4:36 object 'button': slot 'press' has 'becomes: down' but object 'button' has no states")


def test_both_syntaxes_read_the_same_new_fields_and_fmt_round_trips() -> None:
    yaml_scene = afford.load_scene("scenes/drawer.yaml")
    assert yaml_scene.robot.contact == ("pull", "push")
    pull = yaml_scene.object("drawer").states[0].slots[0]
    assert (pull.label, pull.becomes) == ("pull", "open")
    for text, name in ((to_afford(yaml_scene), "x.afford"), (to_yaml(yaml_scene), "x.yaml")):
        again, _ = build_scene(parse_text(text, name), name)
        assert again == yaml_scene
    dsl = afford.load_scene("scenes/button.afford")
    assert dsl.robot.contact == ("press",)
    assert "contact [press]" in to_afford(dsl) and "contact: [press]" in to_yaml(dsl)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes())
def test_random_scenes_with_effects_and_contact_round_trip(scene) -> None:
    for text, name in ((to_afford(scene), "r.afford"), (to_yaml(scene), "r.yaml")):
        again, _ = build_scene(parse_text(text, name), name)
        assert again == scene


def test_schema_describes_the_new_fields() -> None:
    from afford.scene.schema import scene_schema

    schema = scene_schema()
    robot = schema["properties"]["robot"]["properties"]
    assert "contact" in robot and "description" in robot["contact"]
    slot = schema["properties"]["objects"]["items"]["properties"]["slots"]["items"]["oneOf"][1]
    assert "becomes" in slot["properties"]


# -- the compiler ---------------------------------------------------------------------------

def test_contact_actions_give_action_states_that_end_with_done_and_hold_nothing() -> None:
    spec = spec_of("scenes/drawer.yaml")
    kinds = {s["name"]: s for s in spec["states"]}
    assert kinds["ACTION(drawer.closed)"]["contact"] is True
    assert kinds["ACTION(drawer.closed)"]["effect"] == {"object": "drawer", "state": "open"}
    assert "FREE_MOTION(drawer.closed)" not in kinds and "FREE_MOTION(drawer.open)" not in kinds
    exits = {(t["trigger"], t["dest"]) for t in spec["transitions"] if t["source"] == "ACTION(drawer.closed)"}
    assert exits == {("done", "FREE_MOTION"), ("leave", "FREE_MOTION")}
    assert "contact" not in kinds["ACTION(cup)"] and spec["initial_states"] == {"drawer": "closed"}


def test_the_kitchen_gains_only_the_empty_initial_states(kitchen_spec) -> None:
    spec = kitchen_spec
    assert spec["initial_states"] == {}
    assert all(set(s) == {"name", "kind", "object", "target", "label", "constraint"} for s in spec["states"])


def test_spec_reader_checks_the_new_fields() -> None:
    spec = spec_of("scenes/workshop.afford")
    assert afford.SupervisorSpec.from_dict(spec).initial_states == {"lock": "closed"}
    bad = dict(spec, initial_states={"lock": "ajar"})
    with pytest.raises(DataError, match="initial_states: lock.ajar is no object node"):
        afford.SupervisorSpec.from_dict(bad)
    old = {k: v for k, v in spec.items() if k != "initial_states"}  # a file from before issue 10
    assert afford.SupervisorSpec.from_dict(old).initial_states == {"lock": "closed"}


# -- object states at run time --------------------------------------------------------------

@pytest.fixture(scope="module")
def workshop() -> dict:
    return spec_of("scenes/workshop.afford")


def holding_key(spec: dict) -> Supervisor:
    sup = Supervisor(spec, ik=PointIK())
    sup.step(0.0, sup.ee, 0, intent="key")
    sup.fire(afford.runtime.Event("grasp"), 0.01)
    assert sup.state == "FREE_MOTION(key)"
    return sup


def test_only_the_current_state_of_the_lock_is_offered(workshop) -> None:
    sup = holding_key(workshop)
    assert sup.object_states == {"lock": "closed"}
    assert sup.allowed() == {"lock.closed"} and set(sup.candidates()) == {"lock.closed"}
    r = sup.step(0.02, sup.ee, 1, intent="lock.open")
    (ev,) = r.events
    assert not ev.applied and ev.reason == "lock is closed, not open" and r.state == "FREE_MOTION(key)"


def test_an_observed_state_changes_what_is_offered(workshop) -> None:
    sup = holding_key(workshop)
    sup.step(0.02, sup.ee, 1, states={"lock": "open"})
    assert sup.object_states["lock"] == "open" and sup.allowed() == {"lock.open"}
    assert sup.world.changes[-1] == (0.02, "lock", "open", "observed")
    with pytest.raises(InputError, match="'ajar' is not one of its states \\(closed, open\\)"):
        sup.step(0.03, sup.ee, 1, states={"lock": "ajar"})
    with pytest.raises(InputError, match="'key': it is not a stateful object"):
        sup.observe_states({"key": "open"})
    sup.reset()
    assert sup.object_states["lock"] == "closed"


def test_a_completed_unlock_opens_the_lock_and_an_abandoned_one_does_not(workshop) -> None:
    sup = holding_key(workshop)
    sup.step(0.02, sup.ee, 1, intent="lock.closed")
    assert sup.state == "INTERACTION(key, lock.closed)"
    sup.fire(afford.runtime.Event("done", reason="abandoned"), 0.03)
    assert sup.object_states["lock"] == "closed"
    sup.step(0.04, sup.ee, 1, intent="lock.closed")
    sup.fire(afford.runtime.Event("done", reason="complete"), 0.05)
    assert sup.object_states["lock"] == "open" and sup.allowed() == {"lock.open"}
    assert sup.world.changes == [(0.05, "lock", "open", "unlock done")]


def test_the_intention_source_sees_only_current_targets(workshop) -> None:
    seen = []

    class Spy:
        def reset(self) -> None:
            pass

        def update(self, t, position, objects, allowed):
            seen.append(allowed)

    sup = Supervisor(workshop, ik=PointIK(), intent=Spy())
    sup.step(0.0, sup.ee, 0, intent="key")
    sup.fire(afford.runtime.Event("grasp"), 0.01)
    sup.step(0.02, sup.ee, 1)
    sup.step(0.03, sup.ee, 1, states={"lock": "open"})
    assert seen[-2:] == [frozenset({"lock.closed"}), frozenset({"lock.open"})]


# -- contact actions ------------------------------------------------------------------------

BUTTON = [0.72, 0.10, -0.01]  # the button's slot point (scenes/button.afford)


def test_a_press_ends_after_the_dwell_and_is_not_offered_again_until_the_hand_leaves() -> None:
    sup = Supervisor(spec_of("scenes/button.afford"), ik=PointIK())
    above = [0.72, 0.10, 0.12]
    results, states = run(sup, path((above, 1.0, 0), (BUTTON, 1.0, 0), (BUTTON, 0.5, 0)))
    assert states == ["FREE_MOTION", "ACTION(button)", "FREE_MOTION"]
    done = [(r, e) for r in results for e in r.events if e.trigger == "done"]
    assert len(done) == 1 and done[0][1].reason == "complete"
    t_in = next(t for t, s in sup.entered if s == "ACTION(button)")
    assert sup.entered[-1][0] - t_in >= 0.25  # the dwell, at least
    assert sup.allowed() == frozenset()  # spent: the hand is still on the button
    assert any("just let go of or pressed" in str(w) for w in sup.explain())
    # out of the funnel (depth 25 cm) and back down: pressed again
    _, states = run(sup, path((BUTTON, 0.01, 0), ([0.72, 0.10, 0.30], 1.0, 0), (above, 0.8, 0),
                              (BUTTON, 1.0, 0), (BUTTON, 0.5, 0)))
    assert states[-2:] == ["ACTION(button)", "FREE_MOTION"]


def test_a_contact_state_ignores_the_gripper() -> None:
    sup = Supervisor(spec_of("scenes/button.afford"), ik=PointIK())
    sup.step(0.0, sup.ee, 0, intent="button")
    r = sup.step(0.01, sup.ee, 1)
    assert r.state == "ACTION(button)" and not r.events


# -- why nothing happens --------------------------------------------------------------------

def test_explain_says_how_far_the_grasp_point_is(workshop) -> None:
    sup = Supervisor(workshop, ik=PointIK())
    sup.step(0.0, sup.ee, 0, intent="key")
    waits = {w.trigger: w for w in sup.explain()}
    d = float(np.linalg.norm(sup.ee - np.array([0.7, 0.2, -0.04])))
    assert f"{d * 100:.1f} cm from the grasp point, outside its capture zone (3.0 cm)" in waits["grasp"].waiting_for
    assert waits["grasp"].numbers["distance"] == pytest.approx(d)
    assert "the gripper is open" in waits["grasp"].waiting_for and "leave" in waits


def test_explain_names_an_object_in_another_state(workshop) -> None:
    sup = holding_key(workshop)
    waits = [w for w in sup.explain() if w.trigger == "intend"]
    by_target = {w.target: w for w in waits}
    assert by_target["lock.open"].blocked and by_target["lock.open"].waiting_for == "lock is closed, not open"
    assert not by_target["lock.closed"].blocked
    assert "region of lock.closed" in by_target["lock.closed"].waiting_for


def test_explain_gives_the_classifier_probability_against_the_threshold(kitchen_spec) -> None:
    from afford.intent.classifier_source import ClassifierIntent

    sup = Supervisor(kitchen_spec, ik=PointIK(), intent=ClassifierIntent(threshold=0.95, hold=10.0))
    for i, (x, g) in enumerate(path(([0.6, 0.0, 0.2], 0.3, 0))):
        sup.step(i * 0.01, x, g)
    w = next(w for w in sup.explain() if w.target == "lid")
    p = sup.intent_source.probs["lid"]
    assert f"p(lid) = {p:.2f} against the threshold 0.95, held for 10.00 s" in w.waiting_for


def test_closing_the_gripper_in_free_motion_says_why_nothing_is_grasped(kitchen_spec) -> None:
    sup = Supervisor(kitchen_spec, ik=PointIK())
    sup.step(0.0, sup.ee, 0)
    r = sup.step(0.01, sup.ee, 1)
    (ev,) = r.events
    assert not ev.applied and ev.trigger == "grasp" and "no object is intended" in ev.reason
    assert "the nearest grasp point, of lid" in ev.reason
    assert sup.explanations[-1] is ev


# -- inputs checked the same way everywhere -------------------------------------------------

def test_gripper_out_of_range_is_held_with_the_readers_words(tmp_path: Path, kitchen_spec) -> None:
    sup = Supervisor(kitchen_spec, ik=PointIK())
    r = sup.step(0.0, sup.ee, 2.0)
    assert r.hold and r.events[0].reason == "gripper = 2.0 is outside [0, 1]"
    csv = tmp_path / "op.csv"
    csv.write_text("t,x,y,z,gripper\n0,0.6,0,0.2,0\n0.1,0.6,0,0.2,2.0\n")
    assert read_operator(csv).bad == ((3, "gripper = 2.0 is outside [0, 1]"),)


def test_a_hand_outside_the_workspace_is_held_not_followed(tmp_path: Path, kitchen_spec) -> None:
    sup = Supervisor(kitchen_spec, ik=PointIK())
    q = sup.q.copy()
    r = sup.step(0.0, [5.0, 0.0, 0.2], 0)
    assert r.hold and np.array_equal(r.q, q) and r.events[0].reason.startswith("hand x = 5 m is outside the workspace")
    csv = tmp_path / "op.csv"
    csv.write_text("t,x,y,z,gripper\n0,0.6,0,0.2,0\n0.1,5,0,0.2,0\n")
    assert read_operator(csv).bad[0] == (3, r.events[0].reason)


@pytest.mark.parametrize("hand, gripper", [([20.0, 0.0, 0.2], 0.0), ([0.6, 0.0, -1e6], 1.0),
                                           ([0.6, 0.0, 0.2], -0.5), ([2.0, 0.0, 0.2], 3.0)])
def test_the_tick_and_the_readers_refuse_a_sample_in_the_same_words(tmp_path: Path, hand, gripper) -> None:
    """One range check: a hand far beyond the workspace is out of the same box, in the same words."""
    sup = Supervisor(spec_of("scenes/kitchen.yaml"), ik=PointIK())
    r = sup.step(0.0, hand, gripper)
    assert r.hold and r.events[0].reason != "bad sample"
    csv = tmp_path / "op.csv"
    csv.write_text("t,x,y,z,gripper\n0,0.6,0,0.2,0\n0.1," + ",".join(map(str, [*hand, gripper])) + "\n")
    assert read_operator(csv).bad == ((3, r.events[0].reason),)


# -- observed states for the replay ---------------------------------------------------------

def test_observed_states_file_is_checked(tmp_path: Path) -> None:
    f = tmp_path / "s.csv"
    f.write_text("t,object,state\n0.5,lock,open\n1.0,lock,closed\n")
    assert read_observed_states(f) == [(0.5, "lock", "open"), (1.0, "lock", "closed")]
    f.write_text("t,object,state\n1.0,lock,open\n0.5,lock,closed\n")
    with pytest.raises(DataError, match=r"s.csv:3:1: t = 0.5 is before the previous row's 1.0"):
        read_observed_states(f)
    f.write_text("time,obj\n")
    with pytest.raises(DataError, match="the first line must be the header t,object,state"):
        read_observed_states(f)


# -- the property: nothing not current is ever offered ---------------------------------------

@st.composite
def stateful_runs(draw):
    scene = draw(scenes(max_objects=3, robots=robot_models(("baxter",))))  # one arm: its IK, built per example, is not what the property tests
    spec = afford.compile_supervisor(afford.build_graph(scene), scene)
    stateful = {o.name: [s.name for s in o.states] for o in scene.objects if o.states}
    steps = []
    for _ in range(draw(st.integers(1, 12))):
        kind = draw(st.sampled_from(["intend", "observe", "event"]))
        if kind == "intend":
            nodes = [str(o["id"]) for o in spec.objects] or ["none"]
            steps.append(("intend", draw(st.sampled_from(nodes))))
        elif kind == "observe" and stateful:
            obj = draw(st.sampled_from(sorted(stateful)))
            steps.append(("observe", (obj, draw(st.sampled_from(stateful[obj])))))
        else:
            steps.append(("event", (draw(st.sampled_from(["grasp", "leave", "release", "done"])),
                                    draw(st.sampled_from(["complete", "abandoned", "left"])))))
    return spec, steps


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(stateful_runs())
def test_no_supervisor_offers_a_node_not_in_its_objects_current_state(run_) -> None:
    spec, steps = run_
    sup = Supervisor(spec, ik=PointIK())
    node_state = {str(o["id"]): (str(o["object"]), o["state"]) for o in spec.objects}

    def current(node: str) -> bool:
        obj, state = node_state[node]
        return state is None or sup.object_states[obj] == state

    for i, (kind, arg) in enumerate(steps):
        t = 0.01 * i
        if kind == "intend":
            sup.step(t, sup.ee, 0, intent=arg)
        elif kind == "observe":
            sup.step(t, sup.ee, 0, states={arg[0]: arg[1]})
        else:
            sup.fire(afford.runtime.Event(arg[0], reason=arg[1]), t)
        assert all(current(n) for n in sup.allowed())
        assert all(current(n) for n in sup.candidates())
        info = sup.spec.by_name[sup.state]
        if info.kind in ("action", "interaction") and kind == "intend" and sup.entered[-1][0] == t:
            assert current(info.target)  # a state entered this tick acts on a current node


def test_events_log_lines_are_json(tmp_path: Path) -> None:
    from afford.sim.replay import simulate

    rec = tmp_path / "op.csv"
    rec.write_text("t,x,y,z,gripper\n" + "".join(f"{k * 0.05:.2f},0.6,0,0.2,{k % 2}\n" for k in range(10)))
    ev = tmp_path / "ev.jsonl"
    res = simulate("scenes/kitchen.yaml", read_operator(rec), events_log=ev)
    lines = [json.loads(line) for line in ev.read_text().splitlines()]
    grasps = [e for e in lines if e["trigger"] == "grasp"]
    assert grasps and all(not e["applied"] and "no object is intended" in e["reason"] for e in grasps)
    assert dict(res.event_counts)["!grasp"] == len(grasps)
    assert f"!grasp {len(grasps)}" in res.summary()


def test_tracking_summary_leaves_out_the_move_to_the_first_sample(tmp_path: Path) -> None:
    """A recording that starts 25 cm from the neutral pose: the IK's catch-up is not tracking error."""
    from afford.sim.replay import simulate

    rec = tmp_path / "op.csv"
    rec.write_text("t,x,y,z,gripper\n" + "".join(f"{k * 0.1:.1f},0.55,-0.25,0.0,0\n" for k in range(20)))
    res = simulate("scenes/kitchen.yaml", read_operator(rec))
    assert 0.0 < res.settle < 1.0 and res.err_max < 0.005
    assert f"(after the {res.settle:.2f} s move to the first sample)" in res.summary()
    # and why nothing happened: the hand stayed 25 cm from the lid's funnel
    assert "at the end, in FREE_MOTION, waiting for:" in res.summary()
    assert "approach funnel of lid (radius 10.0 cm, depth 40.0 cm); it is outside, 25.0 cm from the goal" in res.summary()


def test_a_confident_classifier_towards_an_unoffered_target_gives_one_event(kitchen_spec) -> None:
    """Heading for the pot with nothing held: the classifier is sure, the FSM filter refuses."""
    from afford.intent.classifier_source import ClassifierIntent

    sup = Supervisor(kitchen_spec, ik=PointIK(), intent=ClassifierIntent())
    results, _ = run(sup, path(([0.80, 0.25, 0.30], 0.6, 0), ([0.80, 0.25, 0.10], 0.8, 0)))
    wishes = [e for r in results for e in r.events if e.trigger == "intend" and not e.applied]
    assert len(wishes) == 1 and wishes[0].target == "pot"
    assert wishes[0].reason.endswith("but pot is not a target from FREE_MOTION")
    assert sup.state == "FREE_MOTION"


def test_an_observation_that_removes_the_current_target_ends_the_state(workshop) -> None:
    sup = holding_key(workshop)
    sup.step(0.02, sup.ee, 1, intent="lock.closed")
    assert sup.state == "INTERACTION(key, lock.closed)"
    r = sup.step(0.03, sup.ee, 1, states={"lock": "open"})
    assert r.events[0].trigger == "done" and r.events[0].reason == "lock is open, not closed now"
    assert r.state == "FREE_MOTION(key)" and sup.object_states["lock"] == "open"
    assert sup.world.changes == [(0.03, "lock", "open", "observed")]  # no effect of an unlock
