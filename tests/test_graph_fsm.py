"""Property tests of the compiler: graph = matching rule, FSM by the paper's rules."""

from __future__ import annotations

from collections import Counter, deque

import networkx as nx
import pytest
from hypothesis import HealthCheck, given, settings
from strategies import scenes
from transitions import MachineError

from afford.compiler.affordance_graph import build_graph, facets
from afford.compiler.emit import artefacts
from afford.compiler.supervisor_rules import compile_supervisor
from afford.spec.machine import build_machine

# (trigger, kind of source, kind of dest): the six kinds of transition the rules give.
ALLOWED = {
    ("intend", "free_motion", "action"),
    ("grasp", "action", "holding"),
    ("leave", "action", "free_motion"),
    ("release", "holding", "free_motion"),
    ("intend", "holding", "interaction"),
    ("done", "interaction", "holding"),
    ("done", "action", "free_motion"),  # a contact action (robot.contact): only from a contact state
}
PROFILE = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def expected_edges(scene) -> Counter:
    nodes = [(scene.robot.name, scene.robot.actions, ())] + [(f.id, f.actions, f.slots) for f in facets(scene)]
    edges = Counter()
    for a, actions, _ in nodes:
        for b, _, slots in nodes[1:]:
            if a == b:
                continue
            for label in set(actions) & {s.label for s in slots}:
                edges[(a, b, label)] += 1
    return edges


@PROFILE
@given(scenes(max_objects=5))
def test_graph_edges_are_exactly_the_matching_rule(scene) -> None:
    g = build_graph(scene)
    assert Counter(list(g.edges(keys=True))) == expected_edges(scene)
    assert g.in_degree(scene.robot.name) == 0
    assert nx.number_of_selfloops(g) == 0
    assert g.number_of_nodes() == 1 + sum(len(o.node_ids()) for o in scene.objects)


@PROFILE
@given(scenes(max_objects=5))
def test_supervisor_follows_the_rules(scene) -> None:
    g = build_graph(scene)
    spec = compile_supervisor(g, scene)
    kinds = {s.name: s.kind for s in spec.states}
    assert len(kinds) == len(spec.states), "state names are unique"
    assert spec.initial == "FREE_MOTION" and kinds["FREE_MOTION"] == "free_motion"
    contact = {s.name for s in spec.states if s.contact}
    for t in spec.transitions:
        assert (t.trigger, kinds[t.source], kinds[t.dest]) in ALLOWED
        if t.trigger == "done" and kinds[t.source] == "action":
            assert t.source in contact
        if t.trigger == "grasp":
            assert t.source not in contact  # a contact action carries nothing
    robot_edges = list(g.out_edges(scene.robot.name, keys=True))
    assert sum(k == "action" for k in kinds.values()) == len(robot_edges)
    assert len(contact) == sum(k in scene.robot.contact for _, _, k in robot_edges)
    held = {v for _, v, k in robot_edges if k not in scene.robot.contact}
    assert {s.object for s in spec.states if s.kind == "holding"} == held
    interactions = [(u, v, k) for u, v, k in g.edges(keys=True) if u in held]
    assert sum(k == "interaction" for k in kinds.values()) == len(interactions)
    for s in spec.states:
        assert (s.constraint is None) == (s.kind in ("free_motion", "holding"))
    # every state reachable from FREE_MOTION
    seen, todo = {"FREE_MOTION"}, deque(["FREE_MOTION"])
    while todo:
        here = todo.popleft()
        for t in spec.transitions:
            if t.source == here and t.dest not in seen:
                seen.add(t.dest)
                todo.append(t.dest)
    assert seen == set(kinds)


@PROFILE
@given(scenes(max_objects=4))
def test_compiling_twice_gives_the_same_bytes(scene) -> None:
    one = artefacts(scene, build_graph(scene), compile_supervisor(build_graph(scene), scene))
    two = artefacts(scene, build_graph(scene), compile_supervisor(build_graph(scene), scene))
    assert one == two


@settings(max_examples=40, deadline=None)
@given(scenes(max_objects=4))
def test_machine_has_no_auto_transitions_and_refuses_what_the_state_does_not_allow(scene) -> None:
    spec = compile_supervisor(build_graph(scene), scene).to_dict()
    m = build_machine(spec)
    assert not any(name.startswith("to_") for name in m.events)
    assert set(m.events) <= {"intend", "grasp", "leave", "release", "done"}
    if "release" in m.events:
        with pytest.raises(MachineError):
            m.model.trigger("release")  # FREE_MOTION holds nothing
    else:
        with pytest.raises(AttributeError):
            m.model.trigger("release")  # no state can release: the event does not exist
    for t in spec["transitions"]:
        if t["source"] == "FREE_MOTION" and t["trigger"] == "intend":
            assert m.model.trigger("intend", target=t["target"], label=t["label"])
            assert m.model.state == t["dest"]
            break


def test_kitchen_is_the_papers_figure_6() -> None:
    from afford.scene.reader import load_scene

    scene = load_scene("scenes/kitchen.yaml")
    g = build_graph(scene)
    assert sorted(g.edges(keys=True)) == [
        ("baxter", "lid", "grasp"), ("baxter", "scoop", "grasp"), ("lid", "pot", "cover"), ("scoop", "pot", "fill")]
    spec = compile_supervisor(g, scene)
    assert [s.name for s in spec.states] == [
        "FREE_MOTION", "ACTION(lid)", "ACTION(scoop)", "FREE_MOTION(lid)", "FREE_MOTION(scoop)",
        "INTERACTION(lid, pot)", "INTERACTION(scoop, pot)"]
    m = build_machine(spec.to_dict())
    for trigger, target, state in [("intend", "lid", "ACTION(lid)"), ("grasp", None, "FREE_MOTION(lid)"),
                                   ("intend", "pot", "INTERACTION(lid, pot)"), ("done", None, "FREE_MOTION(lid)"),
                                   ("release", None, "FREE_MOTION")]:
        m.model.trigger(trigger, **({"target": target} if target else {}))
        assert m.model.state == state
    assert not m.model.trigger("intend", target="pot")  # no FREE_MOTION -> pot transition: refused
    assert m.model.state == "FREE_MOTION"


def test_funnel_is_resolved_into_the_base_frame() -> None:
    from afford.scene.reader import loads_scene

    text = """afford: 1
scene: s
robot: {name: baxter, actions: [grasp]}
objects:
  - name: box
    pose: {position: [1, 2, 3], rpy: [0, 0, 1.5707963267948966]}
    slots:
      - name: grasp
        approach: {point: [0.1, 0, 0], axis: [1, 0, 0], radius: 0.05, depth: 0.2}
"""
    scene, _ = loads_scene(text, "s.yaml")
    c = compile_supervisor(build_graph(scene), scene).state("ACTION(box)").constraint
    assert c["point"] == pytest.approx([1.0, 2.1, 3.0])
    assert c["axis"] == pytest.approx([0.0, 1.0, 0.0])
    import numpy as np

    frame = np.array(c["frame"])
    assert frame.T @ frame == pytest.approx(np.eye(3))
    assert frame[:, 2] == pytest.approx(c["axis"]) and np.linalg.det(frame) == pytest.approx(1.0)


def test_same_edge_kind_with_two_labels_keeps_names_unique() -> None:
    from afford.scene.reader import loads_scene

    text = """afford: 1
scene: s
robot: {name: baxter, actions: [grasp, pinch]}
objects:
  - name: cup
    actions: [pour, tip]
    slots: [grasp, pinch]
  - name: bowl
    slots: [pour, tip]
"""
    scene, _ = loads_scene(text, "s.yaml")
    names = [s.name for s in compile_supervisor(build_graph(scene), scene).states]
    assert names == ["FREE_MOTION", "ACTION(cup:grasp)", "ACTION(cup:pinch)", "FREE_MOTION(cup)",
                     "INTERACTION(cup, bowl:pour)", "INTERACTION(cup, bowl:tip)"]


@pytest.mark.slow  # a second interpreter compiles and draws every scene: 10-25 s on a shared host
def test_the_same_bytes_whatever_the_hash_seed(tmp_path, monkeypatch) -> None:
    """Set and dict orders that follow str hashes would differ between processes: compile and
    draw each shipped scene here (this process's hash seed, random unless PYTHONHASHSEED is set)
    and in a process with another seed, and compare every byte."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    code = ("import sys, afford, pathlib\n"
            "from afford.compiler.pipeline import compile_scene\n"
            "out = pathlib.Path(sys.argv[1]); out.mkdir()\n"
            "for s in sorted(p for p in pathlib.Path('scenes').iterdir() if p.suffix in ('.yaml', '.afford')):\n"
            "    r = compile_scene(s)\n"
            "    files = dict(r.files)\n"
            "    files['fsm.svg'] = afford.export_fsm(r.spec.to_dict(), 'svg').decode()\n"
            "    files['graph.svg'] = afford.export_graph(afford.build_graph(r.scene), 'svg').decode()\n"
            "    for name, text in files.items():\n"
            "        (out / f'{s.stem}-{name}').write_text(text)\n")
    here, there = tmp_path / "here", tmp_path / "there"
    monkeypatch.setattr(sys, "argv", ["-c", str(here)])
    exec(compile(code, "<hash seed probe>", "exec"), {"__name__": "__probe__"})
    seed = "1" if os.environ.get("PYTHONHASHSEED") == "0" else "0"
    done = subprocess.run([sys.executable, "-c", code, str(there)], env={**os.environ, "PYTHONHASHSEED": seed},
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    outs = [{p.name: p.read_bytes() for p in sorted(Path(out).iterdir())} for out in (here, there)]
    assert len(outs[0]) >= 4 * 6
    assert outs[0] == outs[1]
