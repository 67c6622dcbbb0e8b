"""The affordance graph: an edge A -> B labelled s for every s in actions(A) ∩ slots(B)."""

from __future__ import annotations

from collections import defaultdict

import networkx as nx

from afford.compiler.expansion_bound import count_edges
from afford.errors import Diagnostic
from afford.scene.limits import MAX_EDGES
from afford.scene.model import Facet, Scene


def facets(scene: Scene) -> list[Facet]:
    """Every object node of the scene (one per state of a stateful object), in file order."""
    return [f for obj in scene.objects for f in obj.facets()]


def _slot_index(nodes: list[Facet]) -> dict[str, list[Facet]]:
    index: dict[str, list[Facet]] = defaultdict(list)
    for facet in nodes:
        for label in dict.fromkeys(s.label for s in facet.slots):
            index[label].append(facet)
    return index


def build_graph(scene: Scene, max_edges: int = MAX_EDGES) -> nx.MultiDiGraph[str]:
    """The affordance graph of a scene, as a networkx MultiDiGraph (edge key = label).

    Nodes: the robot, then every object node in file order, with attributes `kind`,
    `object`, `state` and `position`. Edges in a deterministic order: by source in node
    order, then by the source's action order, then by target in node order. The time is
    linear in nodes + edges (slots are indexed by label once). More than `max_edges` edges
    is a SceneError at the action that passes the bound, raised before any edge is made.
    """
    count_edges(scene, max_edges)
    g: nx.MultiDiGraph[str] = nx.MultiDiGraph(scene=scene.name)
    robot = scene.robot
    g.add_node(robot.name, kind="robot", object=robot.name, state=None, position=[0.0, 0.0, 0.0])
    nodes = facets(scene)
    positions = {obj.name: list(obj.pose.position) for obj in scene.objects}
    for facet in nodes:
        g.add_node(facet.id, kind="object", object=facet.object, state=facet.state, position=positions[facet.object])
    index = _slot_index(nodes)
    for source, actions in [(robot.name, robot.actions)] + [(f.id, f.actions) for f in nodes]:
        for label in actions:
            for target in index.get(label, ()):
                if target.id != source:
                    g.add_edge(source, target.id, key=label, label=label)
    return g


def holdable(scene: Scene, g: nx.MultiDiGraph[str] | None = None, max_edges: int = MAX_EDGES) -> list[str]:
    """Node ids the robot can hold (targets of robot edges of non-contact actions), in edge order."""
    g = build_graph(scene, max_edges) if g is None else g
    contact = set(scene.robot.contact)
    return list(dict.fromkeys(v for _, v, k in g.out_edges(scene.robot.name, keys=True) if k not in contact))


def graph_warnings(scene: Scene, max_edges: int = MAX_EDGES) -> list[Diagnostic]:
    """Things that are legal but probably not meant: unused actions, edges no state can use."""
    count_edges(scene, max_edges)  # before any node is made: the bounds hold first
    out: list[Diagnostic] = []
    nodes = facets(scene)
    accepted = {s.label for f in nodes for s in f.slots}
    sources = [("robot", scene.robot.name, scene.robot.actions, scene.robot.action_spans)]
    sources += [("object", f.id, f.actions, f.action_spans) for f in nodes]
    reported: set[tuple[str, str]] = set()
    for kind, nid, actions, spans in sources:
        name = nid.partition(".")[0]
        for i, label in enumerate(actions):
            if label in accepted or (name, label) in reported:
                continue
            reported.add((name, label))
            span = spans[i] if i < len(spans) else None
            who = "the robot" if kind == "robot" else f"object '{name}'"
            out.append(Diagnostic(span, f"{who} has the action '{label}' but no object has a slot '{label}': it gives no edge", "warning"))
    g = build_graph(scene, max_edges)
    held = set(holdable(scene, g))
    warned: set[str] = set()
    by_id = {f.id: f for f in nodes}
    for u, v, label in g.edges(keys=True):
        if u == scene.robot.name or u in held or u in warned:
            continue
        warned.add(u)
        facet = by_id[u]
        span = facet.action_spans[facet.actions.index(label)] if facet.action_spans else None
        out.append(
            Diagnostic(
                span,
                f"'{u}' can '{label}' '{v}', but the robot cannot hold '{u}' (none of its slots matches "
                f"the robot's actions {list(scene.robot.actions)}): the edge is kept and gives no supervisor state",
                "warning",
            )
        )
    return out
